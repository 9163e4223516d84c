#include "gesture_learning/robot/trajectory_tracker.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace gesture_learning::robot {

std::string checkTrajectory(const sim::JointTrajectory& t, const sim::RobotModel& model) {
  const std::string what = "joint trajectory" + (t.primitive.empty() ? std::string() : " of '" + t.primitive + "'");
  if (t.joint_names.empty()) return what + ": no joint names";
  if (t.points.empty()) return what + ": no points";
  std::set<std::string> seen;
  for (const std::string& name : t.joint_names) {
    if (model.jointIndex(name) < 0 || model.joints()[static_cast<std::size_t>(model.jointIndex(name))].planar_base)
      return what + ": unknown joint '" + name + "' (the robot description has no such joint)";
    if (!seen.insert(name).second) return what + ": joint '" + name + "' is named twice";
  }
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const sim::TrajectoryPoint& p = t.points[k];
    std::ostringstream where;
    where << what << ": point " << k << " (t=" << p.time << " s)";
    if (p.positions.size() != t.joint_names.size())
      return where.str() + ": " + std::to_string(p.positions.size()) + " positions for " +
             std::to_string(t.joint_names.size()) + " joints";
    if (!p.velocities.empty() && p.velocities.size() != t.joint_names.size())
      return where.str() + ": velocities are neither empty nor one per joint";
    if (!std::isfinite(p.time) || p.time < 0) return where.str() + ": time_from_start must be finite and >= 0";
    if (k > 0 && !(p.time > t.points[k - 1].time)) return where.str() + ": times must strictly increase";
    for (std::size_t j = 0; j < p.positions.size(); ++j) {
      const sim::JointLimits& lim = model.joints()[static_cast<std::size_t>(model.jointIndex(t.joint_names[j]))];
      if (!std::isfinite(p.positions[j]) || p.positions[j] < lim.lower - 1e-6 || p.positions[j] > lim.upper + 1e-6) {
        std::ostringstream os;
        os << where.str() << ": " << t.joint_names[j] << " = " << p.positions[j] << " is outside its limits ["
           << lim.lower << ", " << lim.upper << "]";
        return os.str();
      }
    }
  }
  return "";
}

std::vector<double> positionsAt(const sim::JointTrajectory& t, double tau) {
  const auto& pts = t.points;
  if (tau <= pts.front().time) return pts.front().positions;
  if (tau >= pts.back().time) return pts.back().positions;
  const auto next = std::upper_bound(pts.begin(), pts.end(), tau,
                                     [](double v, const sim::TrajectoryPoint& p) { return v < p.time; });
  const sim::TrajectoryPoint &b = *next, &a = *(next - 1);
  const double s = (tau - a.time) / (b.time - a.time);
  std::vector<double> q(a.positions.size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = a.positions[j] + s * (b.positions[j] - a.positions[j]);
  return q;
}

TrajectoryTracker::TrajectoryTracker(sim::JointTrajectory trajectory, double start, TrackingOptions options)
    : trajectory_(std::move(trajectory)), start_(start), options_(options), last_sample_(start) {
  duration_ = trajectory_.points.empty() ? 0.0 : trajectory_.points.back().time;
}

void TrajectoryTracker::fail(const std::string& why) {
  state_ = State::Failed;
  message_ = why;
}

double TrajectoryTracker::progress(double now) const {
  return duration_ > 0 ? std::min(1.0, std::max(0.0, (now - start_) / duration_)) : 1.0;
}

void TrajectoryTracker::addJointState(const JointSample& sample) {
  if (state_ != State::Running || sample.time < start_) return;
  last_sample_ = std::max(last_sample_, sample.time);
  const double tau = sample.time - start_;
  if (tau > duration_ + options_.settle_time) return;
  // measured position of each trajectory joint
  std::vector<double> measured(trajectory_.joint_names.size());
  for (std::size_t j = 0; j < measured.size(); ++j) {
    const auto it = std::find(sample.names.begin(), sample.names.end(), trajectory_.joint_names[j]);
    const std::size_t i = static_cast<std::size_t>(it - sample.names.begin());
    if (it == sample.names.end() || i >= sample.positions.size())
      return fail("the robot's joint_states lack joint '" + trajectory_.joint_names[j] + "' of the trajectory");
    measured[j] = sample.positions[i];
  }
  ++samples_;
  // Per joint, the distance to the trajectory over the lag window [tau - max_lag, tau]; the trajectory is linear
  // between its points, so the distance on each piece is 0 when the measured value lies between its ends.
  std::vector<double> cuts{std::max(0.0, tau - options_.max_lag)};
  for (const auto& p : trajectory_.points)
    if (p.time > cuts.front() && p.time < tau) cuts.push_back(p.time);
  cuts.push_back(std::max(cuts.front(), tau));
  std::vector<double> error(measured.size(), 1e9);
  std::vector<double> a = positionsAt(trajectory_, cuts.front());
  for (std::size_t c = 1; c < cuts.size(); ++c) {
    const std::vector<double> b = positionsAt(trajectory_, cuts[c]);
    for (std::size_t j = 0; j < measured.size(); ++j) {
      const double lo = std::min(a[j], b[j]), hi = std::max(a[j], b[j]);
      const double d = measured[j] < lo ? lo - measured[j] : measured[j] > hi ? measured[j] - hi : 0.0;
      error[j] = std::min(error[j], d);
    }
    a = b;
  }
  const auto worst = std::max_element(error.begin(), error.end());
  const std::size_t wj = static_cast<std::size_t>(worst - error.begin());
  if (tau <= duration_) {
    worst_ = std::max(worst_, *worst);
    if (*worst > options_.tolerance) {
      std::ostringstream os;
      os.precision(3);
      os << "the robot does not follow the trajectory: " << trajectory_.joint_names[wj] << " is " << *worst
         << " rad from it at t=" << tau << " s (tolerance " << options_.tolerance << " rad, lag allowed "
         << options_.max_lag << " s)";
      fail(os.str());
    }
  } else if (*worst <= options_.tolerance && state_ == State::Running) {
    // arrived at the end posture within settle_time
    worst_ = std::max(worst_, *worst);
    state_ = State::Succeeded;
    std::ostringstream os;
    os.precision(3);
    os << "followed the trajectory (worst joint error " << worst_ << " rad over " << samples_ << " joint states)";
    message_ = os.str();
  }
}

TrajectoryTracker::State TrajectoryTracker::update(double now) {
  if (state_ != State::Running) return state_;
  if (now - last_sample_ > options_.answer_timeout) {
    std::ostringstream os;
    os.precision(3);
    os << "the robot does not answer: no joint_states for " << now - last_sample_ << " s (timeout "
       << options_.answer_timeout << " s)";
    fail(os.str());
  } else if (now > end() + options_.settle_time) {
    std::ostringstream os;
    os.precision(3);
    os << "the robot did not reach the trajectory's end posture within " << options_.settle_time << " s";
    fail(os.str());
  }
  return state_;
}

}  // namespace gesture_learning::robot
