// The simulator's settings (config/sim.yaml): the world's (SimConfig) and the nodelet's own, declared once in
// simSettings(). The tools read the file with loadSimConfig; the Simulator nodelet reads the same keys as private
// ROS parameters (launch/sim.launch loads the file) through the same declarations.
#pragma once

#include "gesture_learning/common/settings.h"
#include "gesture_learning/sim/world.h"

#include <string>

namespace gesture_learning::sim {

// Keys only the Simulator nodelet uses (the tools run the world by hand). Defaults here, the rest in simSettings().
struct SimNodeletOptions {
  double real_time_factor = 1.0;
  bool render_unsubscribed = false;
  bool start_when_watched = false;
  bool wait_for_consumers = true;
  bool pipelined = true;
  double consumer_timeout = 1.0;
  bool hold_for_decisions = false;
  double decision_timeout_s = 20.0;
  std::string urdf_file;        // "" = the package's urdf/nao.urdf (the nodelet finds it)
  std::string primitives_file;  // "" = the package's config/primitives.yaml
};

// Everything config/sim.yaml may hold.
struct SimSettings {
  SimConfig world;
  SimNodeletOptions nodelet;
};

// The one list of the simulator's settings, bound to `s` (which must outlive the group).
common::SettingGroup simSettings(SimSettings& s);

// Throws std::runtime_error (common::SettingError) naming the file and the key at fault: unknown keys, values of
// another type, values out of range. Missing keys keep their defaults.
SimSettings loadSimSettings(const std::string& path);
SimConfig loadSimConfig(const std::string& path);
SimConfig simConfigFromYaml(const std::string& text, const std::string& source_name = "<string>");
// Throws std::runtime_error "<source>: key 'K' must be <range>" for the first value out of its declared range or
// breaking a rule between keys (camera_rate <= physics_rate, ...): what every reader checks after reading.
void validateSimConfig(const SimConfig& c, const std::string& source);


}  // namespace gesture_learning::sim
