// Synthetic feature-graph sequences of simple arm gestures: inputs for tests, benchmarks and the rostest while no
// perception output is at hand. Not a model of perception: clean skeletons with optional noise.
#pragma once

#include "gesture_learning/common/feature_graph.h"

#include <cstdint>
#include <string>

namespace gesture_learning::recognition {

// Frame of a skeleton with the two upper-arm/forearm pairs at the given angles (radians, 0 = pointing right,
// -pi/2 = hanging down), 2 detail vertices per hand, edges head-torso, torso-shoulders, shoulder-elbow, elbow-hand.
common::FeatureGraph syntheticFrame(double left_upper, double left_fore, double right_upper, double right_fore,
                                    double stamp);

// `gesture`: "hit" (right arm rises fast and stays up), "hug" (both arms spread sideways), "wave" (right forearm
// swings), "still" (arms down). `frames` >= 1 frames at 30 Hz from `start_stamp`; `noise` = standard deviation of
// vertex jitter in head heights (0 = none), drawn with `seed`. Throws std::invalid_argument on an unknown gesture.
common::FeatureGraphSequence syntheticGesture(const std::string& gesture, int frames, double noise = 0.0,
                                              std::uint32_t seed = 1, double start_stamp = 0.0);

}  // namespace gesture_learning::recognition
