// Settings declared once per group. A group (the simulator's, perception's, recognition's settings) is one list of
// declarations `group.add(config.field, {key, unit, range, doc})`, written next to its config struct: the field's
// member initializer is the default (C++ defaults a field where it declares it, so `SimConfig{}` and
// `AffinityParams{}` mean the same defaults everywhere), the field's type is the setting's type, and the
// declaration names the key, unit, range and meaning. Every reader goes through the group: the YAML reader
// (readSettingsYaml, the tools), the nodelets' ROS parameter reader (gesture_learning/ros/settings_params.h) and the
// settings tables in docs/ (settingsTable; test_settings keeps them in step). So a misspelt key, a value of the
// wrong type (a bool for an int, text for a number) or out of its range is refused, with the file or node and the
// key named, the same way by every reader.
//
// Hand-written because no packaged C++ library does this: cartographer's LuaParameterDictionary (the model here:
// every option read once, unread keys refused) needs Lua and cartographer; yaml-cpp and XmlRpc give values, not
// declarations. Plain data, no ROS: the core libraries declare their own groups.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace gesture_learning::common {

// A setting that cannot be read: the message names the source (file or node), the key and what is wrong.
class SettingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The values a numeric setting may take: an interval, each end closed, open or absent.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  static Range any() { return {}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range openClosed(double lo, double hi) { return {lo, hi, true, false}; }
  static Range closedOpen(double lo, double hi) { return {lo, hi, false, true}; }
  static Range atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }

  bool contains(double v) const;  // finite and inside
  std::string text() const;       // "[0, 1]", "(0.2, 20]", ">= 0", "> 1", "any"
};

// What a declaration says about a setting besides its field.
struct SettingInfo {
  std::string key;   // "section/name": the path in the YAML file and under the nodelet's private namespace
  std::string unit;  // "m", "Hz", "px", ... ("" = none)
  Range range;       // numbers (every value of a number map); ignored for other types
  std::string doc;   // one line for the settings table
  std::vector<std::string> choices = {};  // text: the allowed values ({} = any text)
};

enum class SettingType { Bool, Int, UInt32, Double, Text, TextList, NumberMap };
std::string typeName(SettingType t);  // "bool", "int", "double", "text", "list of text", "map of numbers"

// A value as a reader found it, before it meets its setting (which checks type and range).
struct SettingValue {
  enum class Kind { Null, Bool, Int, Double, Text, List, Map } kind = Kind::Null;
  bool flag = false;
  long long integer = 0;
  double real = 0;
  std::string text;                                          // Text; also what Null stands for ("~", "")
  std::vector<SettingValue> items;                           // List
  std::vector<std::pair<std::string, SettingValue>> fields;  // Map, in the source's order

  static SettingValue ofBool(bool b);
  static SettingValue ofInt(long long i);
  static SettingValue ofDouble(double d);
  static SettingValue ofText(std::string s);
  std::string describe() const;  // for messages: "bool true", "text 'abc'", "int 3", "a list", "a map"
};

// The settings of one config object, each bound to its field.
class SettingGroup {
 public:
  struct Entry {
    SettingInfo info;
    SettingType type;
    std::string value_text;  // the field's value when it was added: the default, for a default-constructed config
    std::function<void(const SettingValue&)> assign;  // throws SettingError(why) on a wrong type or range
    std::function<std::string()> problem;             // "" or why the field's current value is out of range
    std::function<SettingValue()> current;            // the field's value now (Bool, Int, Double, Text only)
    bool live = false;  // may change while the program runs (dynamic_reconfigure, markLive)
  };

  // name: what the docs and messages call the group ("simulator", "perception", "recognition").
  explicit SettingGroup(std::string name) : name_(std::move(name)) {}
  SettingGroup(const SettingGroup&) = delete;  // entries point into the config they were declared on
  SettingGroup& operator=(const SettingGroup&) = delete;
  SettingGroup(SettingGroup&&) = default;

  void add(bool& field, SettingInfo info);
  void add(int& field, SettingInfo info);
  void add(std::uint32_t& field, SettingInfo info);
  void add(double& field, SettingInfo info);
  void add(std::string& field, SettingInfo info);
  void add(std::vector<std::string>& field, SettingInfo info);
  void add(std::map<std::string, double>& field, SettingInfo info);

  // Declares the settings `keys` live: the program applies a change while it runs (the nodelets through
  // dynamic_reconfigure, whose .cfg entries are generated from these declarations: liveSettingsYaml). Only bools,
  // ints, doubles and texts can be live. Throws std::logic_error for an undeclared key or another type.
  void markLive(const std::vector<std::string>& keys);

  const std::string& name() const { return name_; }
  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(const std::string& key) const;
  // The setting `key` belongs to: its own, or the map setting it lies inside (rest_posture/LShoulderPitch is
  // rest_posture's); null when none.
  const Entry* owner(const std::string& key) const;

  // Sets the field of `key`. Throws SettingError "<source>: unknown key 'K' (did you mean 'L'?)" or
  // "<source>: key 'K' <why>" when the key is unknown, the value of another type or out of range.
  void set(const std::string& key, const SettingValue& value, const std::string& source);
  // Throws SettingError "<source>: key 'K' must be ..." for the first field out of its range (for configs that
  // code filled in, e.g. from command-line options).
  void validate(const std::string& source) const;

 private:
  template <class T>
  void bind(T& field, SettingInfo info, SettingType type);

  std::string name_;
  std::vector<Entry> entries_;
};

// The closest declared key to `key` by edit distance, if it is close enough to be a misspelling ("" if none).
std::string closestKey(const SettingGroup& group, const std::string& key);

// Reads YAML text laid out by sections (config/*.yaml): every scalar, list or map is set through the group, so
// unknown keys and wrong types are refused; keys not in the text keep their values. Plain scalars are typed as
// rosparam (PyYAML, YAML 1.1) types them, because the launch files load the same files as ROS parameters and the
// two readers must agree: `true`/`on`/`yes` are bools, `3` an int, `3.0` a double, `1e-6` (no dot) text.
// Throws SettingError naming `source` (the file) and the key.
void readSettingsYaml(const std::string& text, const std::string& source, SettingGroup& group);
// The same from a file; errors name the file.
void readSettingsFile(const std::string& path, SettingGroup& group);

// The live settings of the group (markLive) as YAML, for the build step that writes the dynamic_reconfigure .cfg
// (cfg/*.cfg read it): a list of {key, type (bool|int|double|str), default, unit, doc, min, max, choices}. min and
// max are the declared range made closed (an open end becomes the nearest value inside it; an int's end the nearest
// integer inside) and are absent for an unbounded end.
std::string liveSettingsYaml(const SettingGroup& group);

// The group as a Markdown table: key | type | default | unit | range | meaning.
std::string settingsTable(const SettingGroup& group);
// Replaces the text between "<!-- settings:NAME -->" and "<!-- /settings:NAME -->" in `document` by the table.
// Throws SettingError when the markers are missing.
std::string withSettingsTable(const std::string& document, const SettingGroup& group);

}  // namespace gesture_learning::common
