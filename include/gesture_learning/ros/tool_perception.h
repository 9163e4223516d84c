// The perception options of the offline tools (extract_dataset, perception_video): one set of flags and defaults,
// read exactly as the Perception nodelet gets them from perception.launch — its config file, then the detector
// file, detector type and segmenter mode set on top as <param>s — so a video or a bag is perceived offline as the
// launched nodelet would perceive it. The defaults are perception.launch's arguments' (the file and detector shipped).
#pragma once

#include "gesture_learning/vision/perception.h"

#include <string>

namespace gesture_learning {

struct ToolPerceptionArgs {
  std::string config;                    // --perception-config; empty = the package's config/perception.yaml
  std::string detector;                  // --detector; empty = the package's models/nao_detector.yaml
  std::string detector_type = "hog_svm"; // --detector-type: hog_svm (the NAO detector) | haar (stock cascades)
  std::string segmentation = "motion";   // --segmentation: motion | oracle (segmenter/mode)
  std::string oracle_robot;              // segmenter/oracle_robot, with segmentation oracle
};

// The usage lines of the shared flags, for a tool's --help.
extern const char* const kToolPerceptionUsage;

// Takes flag `key` with value `value` into `a` when it is one of the shared flags; false otherwise. Throws
// std::invalid_argument for a --segmentation other than motion or oracle.
bool parseToolPerceptionFlag(const std::string& key, const std::string& value, ToolPerceptionArgs& a);

// The options: empty paths become the package's files (packagePath), files that do not exist are an error naming
// the flag, and settings are read and validated through the perception group (errors name the config file and
// "<tool> options").
vision::PerceptionOptions toolPerceptionOptions(ToolPerceptionArgs a, const std::string& tool);

}  // namespace gesture_learning
