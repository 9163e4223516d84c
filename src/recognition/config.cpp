#include "gesture_learning/recognition/config.h"

#include "gesture_learning/recognition/model.h"
#include "yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

namespace gesture_learning::recognition {
namespace {

template <typename T>
void read(const YAML::Node& section, const std::string& key, const std::string& where, T& value) {
  if (!section || !section[key]) return;
  try {
    value = section[key].as<T>();
  } catch (const YAML::Exception&) {
    throw ModelError(where + ": key '" + key + "' is not a valid number");
  }
}

}  // namespace

void validateParams(const AffinityParams& p, const std::string& source) {
  const auto positive = [&](double v, const char* name, bool strict) {
    if (!std::isfinite(v) || !(strict ? v > 0 : v >= 0)) throw ModelError(source + ": affinity." + name + " must be " +
                                                     (strict ? "> 0" : ">= 0") + ", got " + std::to_string(v));
  };
  positive(p.position_weight, "position_weight", false);
  positive(p.length_weight, "length_weight", false);
  positive(p.angle_weight, "angle_weight", false);
  positive(p.missing_vertex_cost, "missing_vertex_cost", true);
  positive(p.missing_edge_cost, "missing_edge_cost", true);
  positive(p.detail_weight, "detail_weight", false);
  positive(p.sigma, "sigma", true);
  positive(p.threshold, "threshold", false);
  if (p.max_details_per_hand < 0 || p.max_details_per_hand > 8)
    throw ModelError(source + ": affinity.max_details_per_hand must be in 0..8 (the exact matching is 2^n)");
}

RecognitionConfig loadRecognitionConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = loadYamlFile(path);
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap() && !root.IsNull()) throw ModelError(path + ": the top level must be a mapping");
  RecognitionConfig c;
  try {  // a section that is not a mapping makes yaml-cpp throw: named with the file
  const YAML::Node a = root["affinity"];
  const std::string where = path + ": affinity";
  read(a, "position_weight", where, c.affinity.position_weight);
  read(a, "length_weight", where, c.affinity.length_weight);
  read(a, "angle_weight", where, c.affinity.angle_weight);
  read(a, "missing_vertex_cost", where, c.affinity.missing_vertex_cost);
  read(a, "missing_edge_cost", where, c.affinity.missing_edge_cost);
  read(a, "detail_weight", where, c.affinity.detail_weight);
  read(a, "max_details_per_hand", where, c.affinity.max_details_per_hand);
  read(a, "sigma", where, c.affinity.sigma);
  read(a, "threshold", where, c.affinity.threshold);
  read(root, "min_frames", path, c.min_frames);
  read(root["dtw"], "band_fraction", path + ": dtw", c.dtw_band_fraction);
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ": " + e.what());
  }
  validateParams(c.affinity, path);
  if (c.min_frames < 1) throw ModelError(path + ": min_frames must be >= 1");
  if (!(c.dtw_band_fraction > 0)) throw ModelError(path + ": dtw.band_fraction must be > 0");
  return c;
}

}  // namespace gesture_learning::recognition
