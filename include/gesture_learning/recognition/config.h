// Recognition's settings (config/recognition.yaml), declared once in recognitionSettings(): the tools read the file
// with loadRecognitionConfig; the Recognition nodelet reads the same keys as private ROS parameters through the same
// declarations.
#pragma once

#include "gesture_learning/common/settings.h"
#include "gesture_learning/recognition/affinity.h"

#include <string>
#include <vector>

namespace gesture_learning::recognition {

// Keys only the Recognition nodelet uses (`nodelet:` in the file). Each initializer is the default.
struct RecognitionNodeletOptions {
  std::string detectors_file, classifier_file;  // "" = cannot classify (reported)
  std::vector<std::string> expected_class_names;
  int expected_substrate_size = 0;
  double buffer_seconds = 30.0;
  double segment_wait_s = 0.5;
  std::string marker_frame = "demonstrator/base_footprint";
  double marker_height = 0.75;
  double marker_lifetime = 5.0;
  double text_size = 0.08;
};

// Each initializer is the default (AffinityParams' in affinity.h); key, unit, range, meaning: recognitionSettings.
struct RecognitionConfig {
  AffinityParams affinity;
  int min_frames = 3;
  double dtw_band_fraction = 0.2;
  RecognitionNodeletOptions nodelet;
};

// The one list of recognition's settings, bound to `c` (which must outlive the group).
common::SettingGroup recognitionSettings(RecognitionConfig& c);

// Reads the file; missing keys keep their defaults. Throws ModelError naming the file and key when a key is
// unknown, a value of another type or out of range.
RecognitionConfig loadRecognitionConfig(const std::string& path);

// Throws ModelError (prefixed with `source`) when an affinity constant is out of its declared range.
void validateParams(const AffinityParams& p, const std::string& source);

}  // namespace gesture_learning::recognition
