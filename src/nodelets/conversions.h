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
