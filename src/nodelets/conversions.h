// Every conversion between ROS messages and core types, in one place (as cartographer_ros' msg_conversion).
// Core types live in gesture_learning::common/sim/vision/recognition; generated messages in gesture_learning.
#pragma once

#include "gesture_learning/FeatureGraph.h"
#include "gesture_learning/common/feature_graph.h"

namespace gesture_learning {

common::FeatureGraph fromMsg(const FeatureGraph& msg);
FeatureGraphPtr toMsg(const common::FeatureGraph& graph, const std_msgs::Header& header);

}  // namespace gesture_learning
