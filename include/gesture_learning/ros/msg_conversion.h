// The ROS side of the package, part 1: every conversion between ROS messages and core types, in one place (as
// cartographer_ros' msg_conversion), used by the nodelets and the offline tools alike and tested on its own
// (test/cpp/test_ros_adapters.cpp). Core types live in gesture_learning::common/sim/vision/recognition; generated
// messages in gesture_learning. Pure functions: no node handle, no parameter server, no ros::Time::now().
#pragma once

#include "gesture_learning/CopyStats.h"
#include "gesture_learning/FeatureGraph.h"
#include "gesture_learning/FeedbackLight.h"
#include "gesture_learning/GestureClassification.h"
#include "gesture_learning/GestureSegment.h"
#include "gesture_learning/LedState.h"
#include "gesture_learning/PrimitiveEvent.h"
#include "gesture_learning/common/copy_auditor.h"
#include "gesture_learning/common/feature_graph.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/robot/trajectory_tracker.h"
#include "gesture_learning/sim/trajectory.h"
#include "gesture_learning/sim/world.h"
#include "gesture_learning/vision/feedback_light.h"
#include "gesture_learning/vision/segmenter.h"

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/Transform.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/Marker.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace gesture_learning {

// --- images ---

// An image as the vision core reads it: the publisher's own buffer for the encodings the core reads (rgb8, bgr8,
// mono8, rgba8, bgra8; `rgb` says which channel order), any other encoding converted to bgr8 by cv_bridge (a copy,
// which the zero-copy audit counts: common::CopyAuditor tells the two apart by pointer). Throws
// cv_bridge::Exception for an encoding cv_bridge cannot convert.
struct ImageView {
  cv_bridge::CvImageConstPtr image;
  bool rgb = false;  // channel order of image->image: RGB(A) rather than BGR(A); false for mono
};
ImageView viewImage(const sensor_msgs::ImageConstPtr& msg);

// A [0, 1] matrix (an affinity matrix) as a mono8 image, 0 -> 0 and 1 -> 255.
sensor_msgs::ImagePtr toMonoImage(const cv::Mat& unit_values, const std_msgs::Header& header);

// --- perception: vision core <-> FeatureGraph / GestureSegment / FeedbackLight / CopyStats ---

common::FeatureGraph fromMsg(const FeatureGraph& msg);
FeatureGraphPtr toMsg(const common::FeatureGraph& graph, const std_msgs::Header& header);
// header = the camera image's header (its frame); the event's own times become the message's stamps.
GestureSegmentPtr toMsg(const vision::SegmentEvent& event, const std_msgs::Header& header);
FeedbackLightPtr toMsg(const vision::FeedbackLightReading& light, const std_msgs::Header& header);
// The zero-copy audit of `topic` so far, stamped with the image's stamp.
CopyStatsPtr toMsg(const common::CopyCounts& counts, const std::string& topic, const ros::Time& stamp);

// --- simulator: sim core <-> PrimitiveEvent / LedState / CameraInfo / JointState / tf / markers ---

// The simulator owns /clock: the core's simulated time is published as ROS time directly.
PrimitiveEventPtr toMsg(const sim::PrimitiveEventData& event);
LedStatePtr toLedMsg(const std::string& robot, sim::LedColour colour, double until, double now);
// SetLeds / LedState colour constant -> core colour; false if out of range.
bool fromMsg(std::uint8_t colour, sim::LedColour& out);
sensor_msgs::CameraInfoPtr toCameraInfo(const sim::PinholeCamera& camera, const std_msgs::Header& header);
// names[i] is at positions[i]; sizes must match (std::invalid_argument otherwise).
sensor_msgs::JointStatePtr toJointState(const std::vector<std::string>& names, const std::vector<double>& positions,
                                        const ros::Time& stamp);
geometry_msgs::Transform toTransform(const Eigen::Isometry3d& pose);
// A primitive's joint trajectory as a robot driver takes it; stamp 0 (the default) means "start when received".
// Velocities are copied when the core computed them; accelerations and efforts stay empty.
trajectory_msgs::JointTrajectory toMsg(const sim::JointTrajectory& trajectory, const ros::Time& start = ros::Time());
// A trajectory as a driver receives it, unchecked: robot::checkTrajectory says whether it can be executed.
sim::JointTrajectory fromMsg(const trajectory_msgs::JointTrajectory& msg);
// A robot's joint state as the bridge's tracker reads it (positions only; names and positions as sent).
robot::JointSample fromMsg(const sensor_msgs::JointState& msg);
// The rviz sphere that shows a robot's chest LEDs, above its head frame; off is drawn grey so it stays visible.
visualization_msgs::Marker toLedMarker(sim::LedColour colour, const std::string& head_frame, int id,
                                       const ros::Time& stamp);

// --- recognition: recognition core -> GestureClassification / marker ---

// A GestureClassification for `segment`: valid with label/probabilities when `result` is given, else
// valid = false with `error` (class names still listed when known).
GestureClassificationPtr toMsg(const GestureSegment& segment, const recognition::Classification* result,
                               const std::string& error, const std::vector<std::string>& class_names);

// How the recognised gesture is drawn in rviz: text `height` m above `frame`, `text_size` m high, shown for
// `lifetime` s (0 = until replaced).
struct GestureMarkerStyle {
  std::string frame;
  double height = 0;
  double text_size = 0;
  double lifetime = 0;
};
// "hit 97 %" in green for a valid classification, "? (cannot classify)" in red otherwise; stamp 0 (the latest
// transform), so the marker follows the robot.
visualization_msgs::MarkerPtr toGestureMarker(const GestureClassification& classification,
                                              const GestureMarkerStyle& style);

}  // namespace gesture_learning
