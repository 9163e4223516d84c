// Internal to the recognition library: a YAML file read for its model and config readers.
#pragma once

#include "gesture_learning/common/text_file.h"
#include "gesture_learning/common/yaml_file.h"
#include "gesture_learning/recognition/model.h"

#include <yaml-cpp/yaml.h>

#include <string>

namespace gesture_learning::recognition {

// The parsed file (common::loadYamlFile); its every problem a ModelError naming the file.
inline YAML::Node loadYamlFile(const std::string& path) {
  try {
    return common::loadYamlFile(path);
  } catch (const common::TextFileError& e) {
    throw ModelError(e.what());
  }
}

}  // namespace gesture_learning::recognition
