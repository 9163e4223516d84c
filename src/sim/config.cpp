#include "gesture_learning/sim/config.h"

#include "gesture_learning/common/text_file.h"
#include "gesture_learning/common/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#ifndef GL_SOURCE_DIR
#define GL_SOURCE_DIR "."
#endif

namespace gesture_learning::sim {

std::string packagePath(const std::string& relative) {
  const char* env = std::getenv("GESTURE_LEARNING_DIR");
  const std::string root = env && *env ? env : GL_SOURCE_DIR;
  return root + "/" + relative;
}

SimConfig loadSimConfig(const std::string& path) {
  try {
    return simConfigFromYaml(common::readTextFile(path), path);
  } catch (const common::TextFileError& e) {
    throw std::runtime_error(std::string("sim config ") + e.what());
  }
}

SimConfig simConfigFromYaml(const std::string& text, const std::string& src) {
  SimConfig c;
  YAML::Node n;
  try {  // nesting, syntax and duplicate keys checked as the Python readers check them (yaml_file.h)
    n = common::parseYaml(text, src);
  } catch (const common::TextFileError& e) {
    throw std::runtime_error(std::string("sim config ") + e.what());
  }
  if (!n.IsMap()) throw std::runtime_error("sim config " + src + ": top level must be a map");
  auto get = [&](const char* key, auto& field) {
    if (!n[key]) return;
    try {
      field = n[key].as<std::decay_t<decltype(field)>>();
    } catch (const YAML::Exception& e) {
      throw std::runtime_error("sim config " + src + ": key '" + key + "': " + e.what());
    }
  };
  get("distance", c.distance);
  get("physics_rate", c.physics_rate);
  get("camera_rate", c.camera_rate);
  get("image_width", c.image_width);
  get("image_height", c.image_height);
  get("hfov_deg", c.hfov_deg);
  get("vfov_deg", c.vfov_deg);
  get("head_pitch", c.head_pitch);
  get("start_time", c.start_time);
  get("seed", c.seed);
  get("randomise", c.randomise);
  get("light_direction_jitter", c.light_direction_jitter);
  get("light_intensity_jitter", c.light_intensity_jitter);
  get("colour_jitter", c.colour_jitter);
  get("pixel_noise", c.pixel_noise);
  get("camera_jitter_rotation", c.camera_jitter_rotation);
  get("camera_jitter_translation", c.camera_jitter_translation);
  get("ik_tolerance", c.ik_tolerance);
  get("tracking_tolerance", c.tracking_tolerance);
  get("room_half_size", c.room_half_size);
  get("room_height", c.room_height);
  get("rest_posture", c.rest_posture);
  validateSimConfig(c, "sim config " + src);
  return c;
}

void validateSimConfig(const SimConfig& c, const std::string& source) {
  // Ranges checked before anything is sized or stepped by them: images up to 4096 px, rates up to 10 kHz.
  auto require = [&](bool ok, const char* key, const char* range) {
    if (!ok) throw std::runtime_error(source + ": key '" + key + "' must be " + range);
  };
  auto within = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  require(c.image_width >= 16 && c.image_width <= 4096, "image_width", "in [16, 4096] px");
  require(c.image_height >= 16 && c.image_height <= 4096, "image_height", "in [16, 4096] px");
  require(within(c.physics_rate, 1, 10000), "physics_rate", "in [1, 10000] Hz");
  require(within(c.camera_rate, 0.1, 1000) && c.camera_rate <= c.physics_rate, "camera_rate",
          "in [0.1, 1000] Hz and <= physics_rate");
  require(within(c.distance, 0.2, 20) && c.distance > 0.2, "distance", "in (0.2, 20] m");
  require(within(c.hfov_deg, 1, 179), "hfov_deg", "in [1, 179] deg");
  require(within(c.vfov_deg, 1, 179), "vfov_deg", "in [1, 179] deg");
  require(within(c.head_pitch, -1.6, 1.6), "head_pitch", "in [-1.6, 1.6] rad");
  require(within(c.start_time, 0, 1e9), "start_time", "in [0, 1e9] s");
  require(within(c.light_direction_jitter, 0, 3.2), "light_direction_jitter", "in [0, 3.2] rad");
  require(within(c.light_intensity_jitter, 0, 1), "light_intensity_jitter", "in [0, 1]");
  require(within(c.colour_jitter, 0, 1), "colour_jitter", "in [0, 1]");
  require(within(c.pixel_noise, 0, 128), "pixel_noise", "in [0, 128] grey levels");
  require(within(c.camera_jitter_rotation, 0, 0.5), "camera_jitter_rotation", "in [0, 0.5] rad");
  require(within(c.camera_jitter_translation, 0, 0.5), "camera_jitter_translation", "in [0, 0.5] m");
  require(within(c.ik_tolerance, 1e-6, 1), "ik_tolerance", "in [1e-6, 1] m");
  require(within(c.tracking_tolerance, 1e-6, 1), "tracking_tolerance", "in [1e-6, 1] m");
  require(within(c.room_half_size, 0.5, 100) && c.room_half_size > c.distance / 2, "room_half_size",
          "in [0.5, 100] m and larger than half the distance");
  require(within(c.room_height, 0.7, 100), "room_height", "in [0.7, 100] m");
  for (const auto& [joint, angle] : c.rest_posture)
    if (!within(angle, -6.3, 6.3)) throw std::runtime_error(source + ": rest_posture." + joint + " must be in [-6.3, 6.3] rad");
}

}  // namespace gesture_learning::sim
