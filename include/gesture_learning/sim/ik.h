// ArmIk: position-only inverse kinematics for one NAO arm, in the torso frame.
//
// KDL (via kdl_parser) gives the chain, its forward kinematics and its Jacobian. The solve itself is a damped
// least-squares iteration written here, because KDL's solvers do not fit this arm: ChainIkSolverPos_NR_JL needs a
// full 6-D pose, which a 5-DoF NAO arm cannot reach in general, and ChainIkSolverPos_LMA (position weights only)
// ignores joint limits. Ours solves position only, keeps every joint inside its URDF limits (joints at a limit
// that push outwards are frozen and the step recomputed), and uses the spare degree of freedom to stay near the
// rest posture, so the arm moves like NAOqi's Cartesian control rather than flipping the elbow.
#pragma once

#include "gesture_learning/sim/robot_model.h"

#include <kdl/chain.hpp>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace gesture_learning::sim {

struct IkResult {
  bool reached = false;      // error <= tolerance
  double error = 0.0;        // m, distance between the reached and the asked position
  int iterations = 0;
};

// The NAO arm joints the IK moves ("LArm": LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll; the wrist and the
// hand keep their value) and the effector link ("l_gripper"), per arm. Throw std::invalid_argument for another name.
const std::vector<std::string>& armIkJoints(const std::string& arm);
const std::string& armTipLink(const std::string& arm);

class ArmIk {
 public:
  // base_link: frame the targets are in ("torso"); tip_link: the effector ("l_gripper").
  // active: joints the solver may move (others keep their value in q).
  ArmIk(const RobotModel& model, const std::string& base_link, const std::string& tip_link,
        const std::vector<std::string>& active);

  // Effector position in the base frame for the full joint vector q.
  Eigen::Vector3d tipPosition(const std::vector<double>& q) const;

  // Moves the active joints of q (the seed, in/out) towards target; q stays within limits.
  IkResult solve(const Eigen::Vector3d& target, std::vector<double>& q, const std::vector<double>& q_rest,
                 double tolerance = 0.01, int max_iterations = 100) const;

  const std::vector<int>& chainJoints() const { return chain_joints_; }   // model joint index per chain joint
  const std::vector<int>& activeJoints() const { return active_; }        // model joint indices

 private:
  const RobotModel* model_;
  KDL::Chain chain_;
  std::vector<int> chain_joints_;
  std::vector<int> active_;
  std::vector<int> active_in_chain_;
};

}  // namespace gesture_learning::sim
