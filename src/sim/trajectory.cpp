#include "gesture_learning/sim/trajectory.h"

#include "gesture_learning/sim/ik.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace gesture_learning::sim {

bool hasBaseMotion(const Primitive& primitive) {
  return std::any_of(primitive.tracks.begin(), primitive.tracks.end(), [](const Track& t) { return t.isBase(); });
}

namespace {

// The instants that must be points (start, every waypoint, the peak, the end) and the regular samples between
// them; a sample closer than a quarter period to such an instant is dropped, so no two points crowd together.
std::vector<double> sampleTimes(const Primitive& p, double period) {
  std::vector<double> events{0.0, p.peakTime(), p.duration()};
  for (const Track& tr : p.tracks)
    for (const Waypoint& w : tr.waypoints) events.push_back(w.t);
  std::sort(events.begin(), events.end());
  events.erase(std::unique(events.begin(), events.end(), [](double a, double b) { return b - a < 1e-9; }), events.end());
  std::vector<double> times = events;
  for (double t = period; t < p.duration(); t += period) {
    const auto near = std::find_if(events.begin(), events.end(), [&](double e) { return std::abs(e - t) < 0.25 * period; });
    if (near == events.end()) times.push_back(t);
  }
  std::sort(times.begin(), times.end());
  return times;
}

}  // namespace

JointTrajectory primitiveTrajectory(const Primitive& p, const RobotModel& model, const std::vector<double>& q_start,
                                    const std::vector<double>& q_rest, const TrajectoryOptions& options) {
  if (!(options.sample_period > 0) || !(options.control_period > 0))
    throw std::runtime_error("trajectory of '" + p.name + "': sample_period and control_period must be > 0 s");
  if (q_start.size() != model.joints().size() || q_rest.size() != model.joints().size())
    throw std::runtime_error("trajectory of '" + p.name + "': start or rest posture has the wrong number of joints");
  JointTrajectory out;
  out.primitive = p.name;
  std::vector<int> joints;   // model index per trajectory joint
  std::map<std::string, std::unique_ptr<ArmIk>> arms;
  std::map<std::string, Eigen::Vector3d> start_tip;
  for (const char* arm : {"LArm", "RArm"}) {
    arms[arm] = std::make_unique<ArmIk>(model, "torso", armTipLink(arm), armIkJoints(arm));
    start_tip[arm] = arms[arm]->tipPosition(q_start);
    for (const std::string& name : armIkJoints(arm)) {
      out.joint_names.push_back(name);
      joints.push_back(model.jointIndex(name));
    }
  }
  // The simulator's execution (World::control and World::step), replayed: the IK target follows the Cartesian path
  // (seeded by its previous value, so it stays on the arm's continuous branch), and the joints move towards it at
  // no more than their URDF velocity. So the trajectory is what the simulated arm does, and it respects the limits
  // a real driver enforces; a primitive faster than the arm can go shows as a waypoint missed, reported below.
  const double peak = p.peakTime();
  const double dt = options.control_period;
  double dt_used = dt;
  std::vector<double> q = q_start, q_target = q_start, q_peak;
  const auto& limits = model.joints();
  auto advance = [&](double tau) {   // one control step ending at tau
    if (tau <= peak + 1e-9) {
      for (const Track& tr : p.tracks) {
        if (tr.isBase()) continue;
        const Eigen::Vector3d& start = start_tip[tr.effector];
        const Eigen::Vector3d value = tr.valueAt(tau, tr.relative ? Eigen::Vector3d::Zero() : start);
        arms[tr.effector]->solve(tr.relative ? Eigen::Vector3d(start + value) : value, q_target, q_rest,
                                 options.ik_tolerance, 30);
      }
      if (tau >= peak - 1e-9) q_peak = q_target;
    } else {
      // back to the start posture in joint space, easing in and out, as World's return phase does
      const double s = p.return_time > 0 ? smoothstep((tau - peak) / p.return_time) : 1.0;
      for (int j : joints) {
        const std::size_t i = static_cast<std::size_t>(j);
        q_target[i] = q_peak[i] + (q_start[i] - q_peak[i]) * s;
      }
    }
    for (int j : joints) {
      const std::size_t i = static_cast<std::size_t>(j);
      const double step = limits[i].velocity * dt_used;
      q[i] = std::min(limits[i].upper, std::max(limits[i].lower, q[i] + std::min(step, std::max(-step, q_target[i] - q[i]))));
    }
  };
  double t_prev = 0.0;
  for (const double tau : sampleTimes(p, options.sample_period)) {
    // equal control steps of at most `dt` from the previous point, the last one ending exactly at tau
    const int n = std::max(1, static_cast<int>(std::ceil((tau - t_prev) / dt - 1e-9)));
    dt_used = (tau - t_prev) / n;
    if (tau > 0)
      for (int k = 1; k <= n; ++k) advance(k == n ? tau : t_prev + k * dt_used);
    t_prev = tau;
    for (const Track& tr : p.tracks) {   // every waypoint: the hand where it was asked to be, at its time
      if (tr.isBase() || tau > peak + 1e-9) continue;
      for (std::size_t wi = 0; wi < tr.waypoints.size(); ++wi) {
        if (std::abs(tr.waypoints[wi].t - tau) > 1e-9) continue;
        const Eigen::Vector3d& start = start_tip[tr.effector];
        const Eigen::Vector3d goal = tr.relative ? Eigen::Vector3d(start + tr.waypoints[wi].value) : tr.waypoints[wi].value;
        const double commanded = (arms[tr.effector]->tipPosition(q_target) - goal).norm();
        const double reached = (arms[tr.effector]->tipPosition(q) - goal).norm();
        if (commanded <= options.ik_tolerance && reached <= options.ik_tolerance) continue;
        std::ostringstream os;
        os.precision(3);
        os << "primitive '" << p.name << "': waypoint " << wi << " of track " << tr.effector << " at (" << goal.x()
           << ", " << goal.y() << ", " << goal.z() << ") m in the torso frame ";
        if (commanded > options.ik_tolerance)
          os << "is unreachable (IK error " << commanded * 100 << " cm > " << options.ik_tolerance * 100 << " cm)";
        else
          os << "comes too soon for the joint velocity limits (the hand is " << reached * 100 << " cm away at t="
             << tau << " s, tolerance " << options.ik_tolerance * 100 << " cm)";
        throw std::runtime_error(os.str());
      }
    }
    TrajectoryPoint pt;
    pt.time = tau;
    for (int j : joints) pt.positions.push_back(q[static_cast<std::size_t>(j)]);
    out.points.push_back(std::move(pt));
  }
  if (options.velocities) {
    const std::size_t n = out.points.size();
    for (std::size_t k = 0; k < n; ++k) {
      TrajectoryPoint& pt = out.points[k];
      pt.velocities.assign(joints.size(), 0.0);
      if (k == 0 || k + 1 == n) continue;   // at rest at the start and at the end
      const TrajectoryPoint &a = out.points[k - 1], &b = out.points[k + 1];
      for (std::size_t j = 0; j < joints.size(); ++j)
        pt.velocities[j] = (b.positions[j] - a.positions[j]) / (b.time - a.time);
    }
  }
  return out;
}

}  // namespace gesture_learning::sim
