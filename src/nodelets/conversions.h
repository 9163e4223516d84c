// Every conversion between ROS messages and core types, in one place (as cartographer_ros' msg_conversion).
// Core types live in gesture_learning::common/sim/vision/recognition; generated messages in gesture_learning.
#pragma once

#include "gesture_learning/FeatureGraph.h"
#include "gesture_learning/common/feature_graph.h"

namespace gesture_learning {

common::FeatureGraph fromMsg(const FeatureGraph& msg);
FeatureGraphPtr toMsg(const common::FeatureGraph& graph, const std_msgs::Header& header);

}  // namespace gesture_learning

// Recognition (appended by the recognition part).
#include "gesture_learning/GestureClassification.h"
#include "gesture_learning/recognition/model.h"

namespace gesture_learning {

// A GestureClassification for `segment`: valid with label/probabilities when `result` is given, else
// valid = false with `error` (class names still listed when known).
GestureClassificationPtr toMsg(const GestureSegment& segment, const recognition::Classification* result,
                               const std::string& error, const std::vector<std::string>& class_names);

}  // namespace gesture_learning
