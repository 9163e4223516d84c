#include "gesture_learning/sim/config.h"

#include <yaml-cpp/yaml.h>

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
  std::ifstream in(path);
  if (!in) throw std::runtime_error("sim config " + path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return simConfigFromYaml(ss.str(), path);
}

SimConfig simConfigFromYaml(const std::string& text, const std::string& src) {
  SimConfig c;
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("sim config " + src + ": " + e.what());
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
  if (c.image_width <= 0 || c.image_height <= 0 || c.physics_rate <= 0 || c.camera_rate <= 0 || c.distance <= 0.2)
    throw std::runtime_error("sim config " + src + ": image size and rates must be positive, distance > 0.2 m");
  return c;
}

}  // namespace gesture_learning::sim
