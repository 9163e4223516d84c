#include "gesture_learning/sim/ik.h"

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>

namespace gesture_learning::sim {

const std::vector<std::string>& armIkJoints(const std::string& arm) {
  static const std::vector<std::string> left{"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll"};
  static const std::vector<std::string> right{"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll"};
  if (arm == "LArm") return left;
  if (arm == "RArm") return right;
  throw std::invalid_argument("unknown arm '" + arm + "' (LArm or RArm)");
}

const std::string& armTipLink(const std::string& arm) {
  static const std::string left = "l_gripper", right = "r_gripper";
  if (arm == "LArm") return left;
  if (arm == "RArm") return right;
  throw std::invalid_argument("unknown arm '" + arm + "' (LArm or RArm)");
}

ArmIk::ArmIk(const RobotModel& model, const std::string& base_link, const std::string& tip_link,
             const std::vector<std::string>& active)
    : model_(&model) {
  if (!model.tree().getChain(base_link, tip_link, chain_))
    throw std::runtime_error("ArmIk: no chain from '" + base_link + "' to '" + tip_link + "' in the robot description");
  for (unsigned s = 0; s < chain_.getNrOfSegments(); ++s) {
    const KDL::Joint& j = chain_.getSegment(s).getJoint();
    if (j.getType() == KDL::Joint::None) continue;
    chain_joints_.push_back(model.jointIndex(j.getName()));
  }
  for (const std::string& name : active) {
    const int idx = model.jointIndex(name);
    auto it = std::find(chain_joints_.begin(), chain_joints_.end(), idx);
    if (idx < 0 || it == chain_joints_.end())
      throw std::runtime_error("ArmIk: joint '" + name + "' is not on the chain " + base_link + " -> " + tip_link);
    active_.push_back(idx);
    active_in_chain_.push_back(static_cast<int>(it - chain_joints_.begin()));
  }
}

Eigen::Vector3d ArmIk::tipPosition(const std::vector<double>& q) const {
  KDL::JntArray jq(static_cast<unsigned>(chain_joints_.size()));
  for (std::size_t i = 0; i < chain_joints_.size(); ++i) jq(static_cast<unsigned>(i)) = q.at(static_cast<std::size_t>(chain_joints_[i]));
  KDL::ChainFkSolverPos_recursive fk(chain_);
  KDL::Frame f;
  fk.JntToCart(jq, f);
  return Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
}

IkResult ArmIk::solve(const Eigen::Vector3d& target, std::vector<double>& q, const std::vector<double>& q_rest,
                      double tolerance, int max_iterations) const {
  KDL::ChainFkSolverPos_recursive fk(chain_);
  KDL::ChainJntToJacSolver jac_solver(chain_);
  const unsigned n = static_cast<unsigned>(chain_joints_.size());
  const int na = static_cast<int>(active_.size());
  KDL::JntArray jq(n);
  KDL::Jacobian jac(n);
  KDL::Frame f;
  const auto& limits = model_->joints();
  IkResult result;
  double best_error = 1e9;
  std::vector<double> best_q = q;
  constexpr double kLambda = 0.03;        // damping (m): keeps steps sane near singularities (elbow straight)
  constexpr double kNullGain = 0.05;      // pull towards the rest posture in the null space
  constexpr double kMaxStep = 0.25;       // rad per iteration
  for (int it = 0; it < max_iterations; ++it) {
    for (unsigned i = 0; i < n; ++i) jq(i) = q[static_cast<std::size_t>(chain_joints_[i])];
    fk.JntToCart(jq, f);
    const Eigen::Vector3d e = target - Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
    const double err = e.norm();
    result.iterations = it;
    if (err < best_error) best_error = err, best_q = q;
    if (err < 5e-4) break;   // 0.5 mm: far below the 1 cm tolerance, and the null-space pull never lets it reach 0
    jac_solver.JntToJac(jq, jac);
    std::vector<bool> frozen(static_cast<std::size_t>(na), false);
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(na);
    for (int pass = 0; pass < na; ++pass) {
      Eigen::MatrixXd J(3, na);
      for (int a = 0; a < na; ++a)
        for (int r = 0; r < 3; ++r) J(r, a) = frozen[static_cast<std::size_t>(a)] ? 0.0 : jac(static_cast<unsigned>(r), static_cast<unsigned>(active_in_chain_[static_cast<std::size_t>(a)]));
      const Eigen::Matrix3d JJt = J * J.transpose() + kLambda * kLambda * Eigen::Matrix3d::Identity();
      const Eigen::MatrixXd Jpinv = J.transpose() * JJt.inverse();
      Eigen::VectorXd rest(na);
      for (int a = 0; a < na; ++a) {
        const std::size_t j = static_cast<std::size_t>(active_[static_cast<std::size_t>(a)]);
        rest(a) = frozen[static_cast<std::size_t>(a)] ? 0.0 : kNullGain * (q_rest[j] - q[j]);
      }
      dq = Jpinv * e + (Eigen::MatrixXd::Identity(na, na) - Jpinv * J) * rest;
      bool changed = false;
      for (int a = 0; a < na; ++a) {
        if (frozen[static_cast<std::size_t>(a)]) { dq(a) = 0; continue; }
        const std::size_t j = static_cast<std::size_t>(active_[static_cast<std::size_t>(a)]);
        const bool at_low = q[j] <= limits[j].lower + 1e-9 && dq(a) < 0;
        const bool at_high = q[j] >= limits[j].upper - 1e-9 && dq(a) > 0;
        if (at_low || at_high) frozen[static_cast<std::size_t>(a)] = true, changed = true;
      }
      if (!changed) break;
    }
    const double m = dq.cwiseAbs().maxCoeff();
    if (m > kMaxStep) dq *= kMaxStep / m;
    for (int a = 0; a < na; ++a) {
      const std::size_t j = static_cast<std::size_t>(active_[static_cast<std::size_t>(a)]);
      q[j] = std::min(limits[j].upper, std::max(limits[j].lower, q[j] + dq(a)));
    }
  }
  // final check on the returned posture
  for (unsigned i = 0; i < n; ++i) jq(i) = q[static_cast<std::size_t>(chain_joints_[i])];
  fk.JntToCart(jq, f);
  const double final_err = (target - Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z())).norm();
  if (final_err > best_error) q = best_q;
  result.error = std::min(final_err, best_error);
  result.reached = result.error <= tolerance;
  return result;
}

}  // namespace gesture_learning::sim
