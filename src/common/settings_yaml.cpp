// The YAML half of settings.h: config/*.yaml text -> SettingValues -> the group.
#include "gesture_learning/common/settings.h"
#include "gesture_learning/common/text_file.h"
#include "gesture_learning/common/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <regex>

namespace gesture_learning::common {

namespace {

std::string withoutUnderscores(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '_'), s.end());
  return s;
}

// A plain scalar typed by PyYAML's implicit resolvers (YAML 1.1), which rosparam uses to load the same files.
// yaml-cpp's own conversions differ (it reads `1e-6` as a number and `y` as a bool; PyYAML reads both as text).
// Sexagesimal numbers (1:30) are left out: no setting is a time of day.
SettingValue plainScalar(const std::string& s) {
  static const std::regex null_re("~|null|Null|NULL|");
  static const std::regex true_re("yes|Yes|YES|true|True|TRUE|on|On|ON");
  static const std::regex false_re("no|No|NO|false|False|FALSE|off|Off|OFF");
  static const std::regex int_re("[-+]?(0|[1-9][0-9_]*)");
  static const std::regex hex_re("[-+]?0x[0-9a-fA-F_]+");
  static const std::regex oct_re("[-+]?0[0-7_]+");
  static const std::regex bin_re("[-+]?0b[0-1_]+");
  static const std::regex float_re("[-+]?([0-9][0-9_]*)\\.[0-9_]*([eE][-+][0-9]+)?|\\.[0-9_]+([eE][-+][0-9]+)?");
  static const std::regex inf_re("[-+]?\\.(inf|Inf|INF)");
  static const std::regex nan_re("\\.(nan|NaN|NAN)");
  // libstdc++'s regex matcher recurses per character: a long scalar (a path, a fuzzed file) skips it. No number,
  // bool or null of YAML is this long.
  if (s.size() > 64) return SettingValue::ofText(s);
  SettingValue v;
  if (std::regex_match(s, null_re)) {
    v.text = s;
    return v;
  }
  if (std::regex_match(s, true_re)) return SettingValue::ofBool(true);
  if (std::regex_match(s, false_re)) return SettingValue::ofBool(false);
  auto integer = [&](int base, std::size_t prefix) {
    std::string digits = withoutUnderscores(s);
    const bool negative = !digits.empty() && digits[0] == '-';
    if (digits[0] == '-' || digits[0] == '+') digits.erase(0, 1);
    digits.erase(0, prefix);
    errno = 0;
    const long long magnitude = std::strtoll(digits.c_str(), nullptr, base);
    if (errno == ERANGE) return SettingValue::ofText(s);  // beyond every int setting: refused as text
    return SettingValue::ofInt(negative ? -magnitude : magnitude);
  };
  if (std::regex_match(s, int_re)) return integer(10, 0);
  if (std::regex_match(s, hex_re)) return integer(16, 2);
  if (std::regex_match(s, bin_re)) return integer(2, 2);
  if (std::regex_match(s, oct_re)) return integer(8, 1);
  if (std::regex_match(s, float_re)) return SettingValue::ofDouble(std::strtod(withoutUnderscores(s).c_str(), nullptr));
  if (std::regex_match(s, inf_re))
    return SettingValue::ofDouble(s[0] == '-' ? -HUGE_VAL : HUGE_VAL);
  if (std::regex_match(s, nan_re)) return SettingValue::ofDouble(std::nan(""));
  return SettingValue::ofText(s);
}

SettingValue toValue(const YAML::Node& n) {
  SettingValue v;
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      return v;
    case YAML::NodeType::Scalar:
      // "!" = quoted (always text); "?" = plain; an explicit !!str tag is text as well
      if (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str") return SettingValue::ofText(n.Scalar());
      return plainScalar(n.Scalar());
    case YAML::NodeType::Sequence:
      v.kind = SettingValue::Kind::List;
      for (const auto& item : n) v.items.push_back(toValue(item));
      return v;
    case YAML::NodeType::Map:
      v.kind = SettingValue::Kind::Map;
      for (const auto& kv : n) v.fields.emplace_back(kv.first.Scalar(), toValue(kv.second));
      return v;
  }
  return v;
}

bool sectionOf(const SettingGroup& group, const std::string& key) {
  for (const auto& e : group.entries())
    if (e.info.key.rfind(key + "/", 0) == 0) return true;
  return false;
}

// Sections (maps whose key no setting has) are walked into; everything else is one setting's value.
void walk(const YAML::Node& map, const std::string& prefix, const std::string& source, SettingGroup& group) {
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) throw SettingError(source + ": a key under '" + prefix + "' is not a plain name");
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "/" + kv.first.Scalar();
    if (!group.find(key) && sectionOf(group, key)) {
      if (!kv.second.IsMap())
        throw SettingError(source + ": key '" + key + "' must be a section (a map of keys), got " +
                           toValue(kv.second).describe());
      walk(kv.second, key, source, group);
    } else {
      group.set(key, toValue(kv.second), source);
    }
  }
}

}  // namespace

void readSettingsYaml(const std::string& text, const std::string& source, SettingGroup& group) {
  YAML::Node root;
  try {  // nesting, syntax, duplicate keys, tabs: checked as the Python readers check them (yaml_file.h)
    root = parseYaml(text, source);
  } catch (const TextFileError& e) {
    throw SettingError(e.what());
  }
  if (root.IsNull()) return;  // an empty file sets nothing
  if (!root.IsMap()) throw SettingError(source + ": the top level must be a map of settings");
  walk(root, "", source, group);
}

void readSettingsFile(const std::string& path, SettingGroup& group) {
  std::string text;
  try {
    text = readTextFile(path);
  } catch (const TextFileError& e) {
    throw SettingError(std::string("cannot read ") + group.name() + " settings: " + e.what());
  }
  readSettingsYaml(text, path, group);
}

}  // namespace gesture_learning::common

namespace gesture_learning::common {

std::string liveSettingsYaml(const SettingGroup& group) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);  // the bounds and defaults read back as the same doubles
  out << YAML::BeginSeq;
  for (const auto& e : group.entries()) {
    if (!e.live) continue;
    const bool integer = e.type == SettingType::Int || e.type == SettingType::UInt32;
    const SettingValue now = e.current();
    out << YAML::BeginMap << YAML::Key << "key" << YAML::Value << e.info.key;
    out << YAML::Key << "type" << YAML::Value
        << (e.type == SettingType::Bool ? "bool" : integer ? "int" : e.type == SettingType::Double ? "double" : "str");
    out << YAML::Key << "default" << YAML::Value;
    if (now.kind == SettingValue::Kind::Bool) out << now.flag;
    else if (now.kind == SettingValue::Kind::Int) out << now.integer;
    else if (now.kind == SettingValue::Kind::Double) out << now.real;
    else out << YAML::DoubleQuoted << now.text;
    out << YAML::Key << "unit" << YAML::Value << YAML::DoubleQuoted << e.info.unit;
    out << YAML::Key << "doc" << YAML::Value << YAML::DoubleQuoted << e.info.doc;
    if (integer || e.type == SettingType::Double) {
      // dynamic_reconfigure clamps to closed bounds; an open end is the nearest value inside it.
      const Range& r = e.info.range;
      const double int_lo = e.type == SettingType::UInt32 ? 0.0 : -2147483648.0, int_hi = 2147483647.0;
      double lo = r.lo, hi = r.hi;
      if (integer) {
        lo = std::isfinite(lo) ? std::max(int_lo, r.lo_open ? std::floor(lo) + 1 : std::ceil(lo)) : int_lo;
        hi = std::isfinite(hi) ? std::min(int_hi, r.hi_open ? std::ceil(hi) - 1 : std::floor(hi)) : int_hi;
        if (lo > int_lo || e.type == SettingType::UInt32) out << YAML::Key << "min" << YAML::Value << static_cast<long long>(lo);
        if (hi < int_hi) out << YAML::Key << "max" << YAML::Value << static_cast<long long>(hi);
      } else {
        if (std::isfinite(lo))
          out << YAML::Key << "min" << YAML::Value << (r.lo_open ? std::nextafter(lo, INFINITY) : lo);
        if (std::isfinite(hi))
          out << YAML::Key << "max" << YAML::Value << (r.hi_open ? std::nextafter(hi, -INFINITY) : hi);
      }
    }
    out << YAML::Key << "choices" << YAML::Value << YAML::Flow << e.info.choices;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  return std::string(out.c_str()) + "\n";
}

}  // namespace gesture_learning::common
