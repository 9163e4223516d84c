// config/recognition.yaml for the offline tools (the nodelet reads the same keys as ROS parameters).
#pragma once

#include "gesture_learning/recognition/affinity.h"

#include <string>

namespace gesture_learning::recognition {

struct RecognitionConfig {
  AffinityParams affinity;
  int min_frames = 3;
  double dtw_band_fraction = 0.2;
};

// Reads the `affinity`, `min_frames` and `dtw` sections; missing keys keep their defaults. Throws ModelError
// naming the file and key when a value is not a number or out of range.
RecognitionConfig loadRecognitionConfig(const std::string& path);

// Throws ModelError (prefixed with `source`) when a constant is out of range (negative weight, sigma <= 0, ...).
void validateParams(const AffinityParams& p, const std::string& source);

}  // namespace gesture_learning::recognition
