// Internal to the recognition library: a YAML file read for its model and config readers.
#pragma once

#include "gesture_learning/common/text_file.h"
#include "gesture_learning/recognition/model.h"

#include <yaml-cpp/yaml.h>

#include <string>

namespace gesture_learning::recognition {

// The parsed file; ModelError when it is missing, a folder, too large or nested too deep for yaml-cpp's
// recursive parser (text_file.h says why). yaml-cpp's own syntax errors are left to the caller (YAML::Exception).
inline YAML::Node loadYamlFile(const std::string& path) {
  std::string text;
  try {
    text = common::readTextFile(path);
  } catch (const common::TextFileError& e) {
    throw ModelError(e.what());
  }
  const std::string nesting = common::nestingProblem(text);
  if (!nesting.empty()) throw ModelError(path + ": " + nesting);
  return YAML::Load(text);
}

}  // namespace gesture_learning::recognition
