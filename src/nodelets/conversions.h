// Every conversion between ROS messages and core types, in one place (as cartographer_ros' msg_conversion).
// Core types live in gesture_learning::common/sim/vision/recognition; generated messages in gesture_learning.
#pragma once

#include "gesture_learning/FeatureGraph.h"
#include "gesture_learning/FeedbackLight.h"
#include "gesture_learning/GestureSegment.h"
#include "gesture_learning/common/feature_graph.h"
#include "gesture_learning/vision/feedback_light.h"
#include "gesture_learning/vision/segmenter.h"

namespace gesture_learning {

common::FeatureGraph fromMsg(const FeatureGraph& msg);
FeatureGraphPtr toMsg(const common::FeatureGraph& graph, const std_msgs::Header& header);

// Perception outputs (vision core -> messages); header = the camera image's header.
GestureSegmentPtr toMsg(const vision::SegmentEvent& event, const std_msgs::Header& header);
FeedbackLightPtr toMsg(const vision::FeedbackLightReading& light, const std_msgs::Header& header);

}  // namespace gesture_learning

// --- sim part: simulator core <-> LedState / PrimitiveEvent / CameraInfo ---
#include "gesture_learning/LedState.h"
#include "gesture_learning/PrimitiveEvent.h"
#include "gesture_learning/sim/world.h"

#include <sensor_msgs/CameraInfo.h>

namespace gesture_learning {

// stamp_offset: simulated time of the core is published as ROS time directly (the simulator owns /clock).
PrimitiveEventPtr toMsg(const sim::PrimitiveEventData& event);
LedStatePtr toLedMsg(const std::string& robot, sim::LedColour colour, double until, double now);
sensor_msgs::CameraInfoPtr toCameraInfo(const sim::PinholeCamera& camera, const std_msgs::Header& header);
// SetLeds / LedState colour constant -> core colour; false if out of range.
bool fromMsg(std::uint8_t colour, sim::LedColour& out);

}  // namespace gesture_learning
