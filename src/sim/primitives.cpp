#include "gesture_learning/sim/primitives.h"

#include "gesture_learning/common/text_file.h"
#include "gesture_learning/common/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>

namespace gesture_learning::sim {

double unitUniform(std::uint32_t bits) { return static_cast<double>(bits) / 4294967296.0; }

double smoothstep(double s) {
  s = std::min(1.0, std::max(0.0, s));
  return s * s * (3.0 - 2.0 * s);
}

Eigen::Vector3d Track::valueAt(double tau, const Eigen::Vector3d& origin) const {
  Eigen::Vector3d from = origin;
  double t_from = 0.0;
  for (const Waypoint& w : waypoints) {
    if (tau <= w.t) return from + (w.value - from) * smoothstep((tau - t_from) / (w.t - t_from));
    from = w.value;
    t_from = w.t;
  }
  return waypoints.empty() ? origin : waypoints.back().value;
}

double Primitive::peakTime() const {
  double t = 0.0;
  for (const Track& tr : tracks)
    if (!tr.waypoints.empty()) t = std::max(t, tr.waypoints.back().t);
  return t;
}

PrimitiveLibrary PrimitiveLibrary::fromFile(const std::string& path) {
  try {
    return fromYaml(common::readTextFile(path), path);
  } catch (const common::TextFileError& e) {
    throw std::runtime_error(std::string("primitives file ") + e.what());
  }
}

PrimitiveLibrary PrimitiveLibrary::fromYaml(const std::string& text, const std::string& src) {
  YAML::Node root;
  try {  // nesting, syntax and duplicate keys checked as the Python readers check them (yaml_file.h)
    root = common::parseYaml(text, src);
  } catch (const common::TextFileError& e) {
    throw std::runtime_error(std::string("primitives file ") + e.what());
  }
  auto fail = [&](const std::string& where, const std::string& what) {
    throw std::runtime_error("primitives file " + src + ": " + where + ": " + what);
  };
  if (!root.IsMap() || !root["primitives"] || !root["primitives"].IsMap())
    fail("top level", "needs a map 'primitives: {name: {...}}'");
  PrimitiveLibrary lib;
  try {  // every yaml-cpp conversion below: a wrong type is named with the file
    const double time_scale = root["time_scale"] ? root["time_scale"].as<double>() : 1.0;
    if (!(time_scale > 0 && time_scale <= 100)) fail("time_scale", "must be in (0, 100]");
    if (root["perturbation"]) lib.perturbation_ = root["perturbation"].as<double>();
    if (!(lib.perturbation_ >= 0 && lib.perturbation_ < 0.2)) fail("perturbation", "must be in [0, 0.2) m");
    for (const auto& kv : root["primitives"]) {
      Primitive p;
      p.name = kv.first.as<std::string>();
      const YAML::Node& n = kv.second;
      const std::string where = "primitive '" + p.name + "'";
      if (!n.IsMap()) fail(where, "must be a map");
      p.role = n["role"] ? n["role"].as<std::string>() : "";
      if (p.role != "gesture" && p.role != "reaction") fail(where + ".role", "must be 'gesture' or 'reaction'");
      p.description = n["description"] ? n["description"].as<std::string>() : "";
      p.return_time = (n["return"] ? n["return"].as<double>() : 1.0) * time_scale;
      if (!(p.return_time >= 0 && p.return_time <= kMaxPrimitiveSeconds))
        fail(where + ".return", "must be in [0, " + std::to_string(static_cast<int>(kMaxPrimitiveSeconds)) + "] s");
      if (!n["tracks"] || !n["tracks"].IsSequence()) fail(where + ".tracks", "needs a list of tracks");
      for (std::size_t ti = 0; ti < n["tracks"].size(); ++ti) {
        const YAML::Node& tn = n["tracks"][ti];
        const std::string tw = where + ".tracks[" + std::to_string(ti) + "]";
        Track tr;
        tr.effector = tn["effector"] ? tn["effector"].as<std::string>() : "";
        if (tr.effector != "LArm" && tr.effector != "RArm" && tr.effector != "base")
          fail(tw + ".effector", "must be LArm, RArm or base (got '" + tr.effector + "')");
        const std::string mode = tn["mode"] ? tn["mode"].as<std::string>() : "relative";
        if (mode != "relative" && mode != "absolute") fail(tw + ".mode", "must be relative or absolute");
        tr.relative = mode == "relative";
        if (tr.isBase() && !tr.relative) fail(tw + ".mode", "base motion is always relative to the start pose");
        if (!tn["waypoints"] || !tn["waypoints"].IsSequence() || tn["waypoints"].size() == 0)
          fail(tw + ".waypoints", "needs at least one waypoint");
        double last_t = 0.0;
        for (std::size_t wi = 0; wi < tn["waypoints"].size(); ++wi) {
          const YAML::Node& wn = tn["waypoints"][wi];
          const std::string ww = tw + ".waypoints[" + std::to_string(wi) + "]";
          Waypoint w;
          if (!wn["t"]) fail(ww, "needs t (s)");
          w.t = wn["t"].as<double>() * time_scale;
          if (!(w.t > last_t)) fail(ww + ".t", "times must increase and be > 0");
          // a robot busy for ever is a typo, not a gesture: the thesis' longest primitive takes 4 s
          if (!(w.t <= kMaxPrimitiveSeconds))
            fail(ww + ".t", "must be <= " + std::to_string(static_cast<int>(kMaxPrimitiveSeconds)) + " s");
          last_t = w.t;
          const char* key = tr.isBase() ? "pose" : "xyz";
          if (!wn[key] || !wn[key].IsSequence() || wn[key].size() != 3)
            fail(ww + "." + key, tr.isBase() ? "needs [x, y, yaw] (m, m, rad)" : "needs [x, y, z] (m)");
          for (int c = 0; c < 3; ++c) {
            w.value[c] = wn[key][c].as<double>();
            if (!std::isfinite(w.value[c]) || std::abs(w.value[c]) > 10)
              fail(ww + "." + key, "values must be finite and within 10 (m or rad)");
          }
          tr.waypoints.push_back(w);
        }
        p.tracks.push_back(tr);
      }
      if (p.tracks.empty()) fail(where + ".tracks", "is empty");
      lib.primitives_[p.name] = p;
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("primitives file " + src + ": " + e.what());
  }
  if (lib.primitives_.empty()) fail("primitives", "is empty");
  return lib;
}

const Primitive* PrimitiveLibrary::find(const std::string& name) const {
  auto it = primitives_.find(name);
  return it == primitives_.end() ? nullptr : &it->second;
}

std::vector<std::string> PrimitiveLibrary::names(const std::string& role) const {
  std::vector<std::string> out;
  for (const auto& kv : primitives_)
    if (role.empty() || kv.second.role == role) out.push_back(kv.first);
  return out;
}

Primitive PrimitiveLibrary::perturbed(const Primitive& p, std::uint32_t seed) const {
  Primitive q = p;
  std::mt19937 rng(seed);
  for (Track& tr : q.tracks) {
    if (tr.isBase()) continue;  // the thesis perturbed the arm's Cartesian targets only
    for (Waypoint& w : tr.waypoints)
      for (int c = 0; c < 3; ++c) w.value[c] += perturbation_ * (2.0 * unitUniform(rng()) - 1.0);
  }
  return q;
}

PrimitiveFile::PrimitiveFile(std::string path) : path_(std::move(path)) {
  library_ = std::make_unique<PrimitiveLibrary>(PrimitiveLibrary::fromFile(path_));
  std::error_code ec;
  stamp_ = std::filesystem::last_write_time(path_, ec).time_since_epoch().count();
  size_ = std::filesystem::file_size(path_, ec);
}

std::string PrimitiveFile::refresh() {
  std::error_code ec;
  const auto stamp = std::filesystem::last_write_time(path_, ec).time_since_epoch().count();
  if (ec) return "primitives file " + path_ + ": " + ec.message() + " (keeping the previous primitives)";
  const auto size = std::filesystem::file_size(path_, ec);
  if (stamp == stamp_ && size == size_) return "";
  try {
    library_ = std::make_unique<PrimitiveLibrary>(PrimitiveLibrary::fromFile(path_));
  } catch (const std::exception& e) {
    return std::string(e.what()) + " (keeping the previous primitives)";
  }
  stamp_ = stamp;
  size_ = size;
  return "";
}

}  // namespace gesture_learning::sim
