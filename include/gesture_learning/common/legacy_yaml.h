#pragma once

#include <string>

namespace gesture_learning::common {

// Rewrites FileStorage YAML text written by OpenCV 2.x/3.x into the form OpenCV 4.6 accepts: a `---` line after
// the `%YAML:1.0` directive, and the keys of every `!!opencv-matrix` mapping in the order rows, cols, dt, data.
// Text that is already canonical comes back unchanged. `source` names the file in error messages.
// Throws DatasetError when a matrix mapping lacks one of the four keys or its data list is not closed.
std::string normaliseLegacyOpenCvYaml(const std::string& text, const std::string& source);

}  // namespace gesture_learning::common
