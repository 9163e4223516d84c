// The ROS-free core of the robot bridge (issue 24, point 2): whether a robot that was sent a primitive's joint
// trajectory (sim/trajectory.h) follows it, judged from its joint_states alone, as a bridge to a NAO or a
// ros_control arm must judge it (such a robot reports no success of its own on a trajectory topic).
//
// A robot follows when, at every joint state it reports while the trajectory runs (and for settle_time after its
// end), each trajectory joint is within `tolerance` of where the trajectory was at some instant of the last
// `max_lag` seconds: a position-controlled joint trails its command, and the lag allowance keeps a good robot from
// failing for that. A robot that stays put, moves the wrong way, leaves out a joint, or goes silent fails, with
// the joint, the error and the time in the reason.
#pragma once

#include "gesture_learning/sim/robot_model.h"
#include "gesture_learning/sim/trajectory.h"

#include <string>
#include <vector>

namespace gesture_learning::robot {

struct TrackingOptions {
  double tolerance = 0.15;       // rad: the largest distance of a joint from the trajectory at any joint state
  double max_lag = 0.25;         // s: how far behind the trajectory a joint may trail
  double settle_time = 0.5;      // s after the trajectory's end during which the robot may still arrive
  double answer_timeout = 2.0;   // s without a joint state while the trajectory runs: the robot does not answer
};

struct JointSample {
  double time = 0.0;             // s, the joint state's stamp (the robot's clock = ROS time)
  std::vector<std::string> names;
  std::vector<double> positions;
};

// "" or why a trajectory cannot be sent to a robot with this model: no joints or points, an unknown or repeated
// joint name, a point without one position per joint, times that do not start at >= 0 and strictly increase,
// non-finite values, positions outside the joint limits.
std::string checkTrajectory(const sim::JointTrajectory& trajectory, const sim::RobotModel& model);

// The trajectory's positions at t s after its start: linear between points, held before the first and after the
// last (the spline a controller fits differs by less than the tolerance at 0.05 s sampling).
std::vector<double> positionsAt(const sim::JointTrajectory& trajectory, double t);

class TrajectoryTracker {
 public:
  enum class State { Running, Succeeded, Failed };

  // start: the time (s) the trajectory's time_from_start counts from. The trajectory must pass checkTrajectory.
  TrajectoryTracker(sim::JointTrajectory trajectory, double start, TrackingOptions options = {});

  // A joint state from the robot. Samples before the start are ignored; the first that lacks a trajectory joint
  // fails the execution (named).
  void addJointState(const JointSample& sample);
  // Advances the verdict to `now`: Succeeded once settle_time has passed after the end with every sample within
  // tolerance; Failed at the first sample out of tolerance, or when no sample came for answer_timeout.
  State update(double now);

  State state() const { return state_; }
  const std::string& message() const { return message_; }   // the reason, or a summary on success
  double worstError() const { return worst_; }              // rad, over the samples so far
  double end() const { return start_ + duration_; }          // s, when the trajectory's last point is due
  double progress(double now) const;                         // 0..1 of the trajectory's duration

 private:
  void fail(const std::string& why);

  sim::JointTrajectory trajectory_;
  double start_, duration_;
  TrackingOptions options_;
  State state_ = State::Running;
  std::string message_;
  double worst_ = 0.0;
  double last_sample_;            // s: time of the last joint state (the start until one comes)
  std::size_t samples_ = 0;
};

}  // namespace gesture_learning::robot
