#include "gesture_learning/vision/options.h"

#include "gesture_learning/common/text_file.h"
#include "gesture_learning/common/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace gesture_learning::vision {

void validate(const PerceptionOptions& o) {
  auto require = [](bool ok, const char* key, const char* why) {
    if (!ok) throw std::invalid_argument(std::string("perception option ") + key + ": " + why);
  };
  require(o.working_width >= 0, "working_width", "must be >= 0 (0 = keep the input size)");
  require(o.detector.min_head_fraction > 0 && o.detector.min_head_fraction < o.detector.max_head_fraction,
          "detector/min_head_fraction", "must be > 0 and < detector/max_head_fraction");
  require(o.detector.scale_step > 1.0, "detector/scale_step", "must be > 1");
  require(o.detector.head_region_top < o.detector.head_region_bottom, "detector/head_region_top",
          "must be < head_region_bottom");
  require(o.detector.head_region_left < o.detector.head_region_right, "detector/head_region_left",
          "must be < head_region_right");
  require(o.motion.history > 0, "motion/history", "must be > 0 frames");
  require(o.motion.stabilise_max_shift >= 0 && o.motion.stabilise_max_shift < 0.5, "motion/stabilise_max_shift",
          "must be in [0, 0.5) of the image width (0 = off)");
  require(o.motion.stabilise_scale > 0 && o.motion.stabilise_scale <= 1, "motion/stabilise_scale",
          "must be in (0, 1] of the image size");
  require(o.motion.stabilise_body_margin >= 0, "motion/stabilise_body_margin", "must be >= 0 head heights");
  require(o.motion.jitter_shift >= 0 && o.motion.jitter_shift < 0.05, "motion/jitter_shift",
          "must be in [0, 0.05) of the image width (0 = off)");
  require(o.motion.jitter_tolerance >= 0 && o.motion.jitter_tolerance <= 255, "motion/jitter_tolerance",
          "must be 0..255 levels");
  require(o.motion.camera_motion_fraction > 0 && o.motion.camera_motion_fraction <= 1,
          "motion/camera_motion_fraction", "must be in (0, 1] (1 = never restart the background)");
  require(o.segmenter.stop_threshold <= o.segmenter.start_threshold, "segmenter/stop_threshold",
          "must be <= start_threshold (hysteresis)");
  require(o.segmenter.energy_statistic == "median" || o.segmenter.energy_statistic == "mean",
          "segmenter/energy_statistic", "must be median or mean");
  require(o.segmenter.mode == "motion" || o.segmenter.mode == "oracle", "segmenter/mode", "must be motion or oracle");
  require(o.light.min_lit_fraction > 0 && o.light.full_lit_fraction >= o.light.min_lit_fraction,
          "feedback_light/min_lit_fraction", "must be > 0 and <= full_lit_fraction");
}

PerceptionOptions loadOptionsFile(const std::string& path) {
  YAML::Node root;
  try {
    // nesting, syntax and duplicate keys checked as the Python readers check them (yaml_file.h)
    root = common::parseYaml(common::readTextFile(path), "the file");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read perception options (" + e.what() + ")");
  }
  PerceptionOptions o;
  visitOptions(o, [&](const std::string& key, auto& field) {
    YAML::Node n;
    n.reset(root);  // reset, not assignment: assigning a Node writes through to the tree
    std::stringstream ss(key);
    std::string part;
    while (std::getline(ss, part, '/')) {
      const YAML::Node& cn = n;
      if (!cn.IsMap() || !cn[part]) return;  // missing: keep the default
      n.reset(cn[part]);
    }
    try {
      field = n.as<std::decay_t<decltype(field)>>();
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(path + ": field '" + key + "' has a bad value (" + e.what() + ")");
    }
  });
  try {
    validate(o);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return o;
}

}  // namespace gesture_learning::vision
