// Loading config/sim.yaml into a SimConfig (tools read the file directly; the nodelet reads the same keys as ROS
// parameters, loaded from that file by the launch file).
#pragma once

#include "gesture_learning/sim/world.h"

#include <string>

namespace gesture_learning::sim {

// Throws std::runtime_error naming the file and the key at fault. Missing keys keep their defaults.
SimConfig loadSimConfig(const std::string& path);
SimConfig simConfigFromYaml(const std::string& text, const std::string& source_name = "<string>");
// Throws std::runtime_error "<source>: key 'K' must be <range>" for the first value out of its range (what the
// YAML reader and the simulator nodelet's parameter reader both check).
void validateSimConfig(const SimConfig& c, const std::string& source);

// Paths of the package's own files, found relative to this source tree (GL_SOURCE_DIR, set by CMake) or, at run
// time, through the ROS_PACKAGE_PATH-free fallback `GESTURE_LEARNING_DIR` environment variable.
std::string packagePath(const std::string& relative);

}  // namespace gesture_learning::sim
