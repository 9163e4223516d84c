// A primitive as a joint trajectory: what a position-controlled robot executes (a NAO through naoqi_driver, a
// ros_control joint trajectory controller), computed by the same IK and along the same Cartesian path as the
// simulator's own execution (World). The ROS side converts it to trajectory_msgs/JointTrajectory
// (ros/msg_conversion.h); `export_primitive` prints it.
//
// Joints: both arms' IK joints (armIkJoints), named as on a NAO, for every primitive; an arm without a track holds
// its start posture, so every trajectory commands the same joints. A primitive's base track (approach, evade) is
// the robot walking: a NAO does that through its own locomotion, not through joints, so it is not part of the
// trajectory (hasBaseMotion says it is there).
#pragma once

#include "gesture_learning/sim/primitives.h"
#include "gesture_learning/sim/robot_model.h"

#include <string>
#include <vector>

namespace gesture_learning::sim {

struct TrajectoryPoint {
  double time = 0.0;                // s from the start (time_from_start)
  std::vector<double> positions;    // rad, one per joint name
  std::vector<double> velocities;   // rad/s, one per joint name, or empty (TrajectoryOptions::velocities off)
};

struct JointTrajectory {
  std::string primitive;
  std::vector<std::string> joint_names;
  std::vector<TrajectoryPoint> points;   // times strictly increasing; the first at 0 (the start posture)
};

struct TrajectoryOptions {
  double sample_period = 0.05;   // s between points on the Cartesian path; every waypoint time is a point as well
  double control_period = 1.0 / 120;   // s: the simulator's physics step, at which the joints follow the IK
  double ik_tolerance = 0.01;    // m: a waypoint the arm cannot bring its hand this close to is an error
  bool velocities = true;        // central differences of the positions; 0 at the first and last point
};

// q_start: the posture the primitive starts from (one value per model joint; restPosture() for the simulator's
// primitives, which start and end there); q_rest: the posture the IK's spare degree of freedom stays near.
// The joints move as the simulator moves them: towards the IK solution of the path, at no more than their URDF
// velocity. Throws std::runtime_error naming the primitive, the track and the waypoint that is out of reach or that
// the arm cannot get to in time (farther than ik_tolerance at its time), or for a period that is not positive.
JointTrajectory primitiveTrajectory(const Primitive& primitive, const RobotModel& model,
                                    const std::vector<double>& q_start, const std::vector<double>& q_rest,
                                    const TrajectoryOptions& options = {});

bool hasBaseMotion(const Primitive& primitive);

}  // namespace gesture_learning::sim
