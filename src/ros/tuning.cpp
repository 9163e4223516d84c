#include "gesture_learning/ros/tuning.h"

#include <algorithm>

namespace gesture_learning {

std::string tuningName(const std::string& key) {
  std::string name = key;
  std::replace(name.begin(), name.end(), '/', '_');
  std::replace(name.begin(), name.end(), '.', '_');
  return name;
}

dynamic_reconfigure::Config tuningMessage(const common::SettingGroup& group) {
  using K = common::SettingValue::Kind;
  dynamic_reconfigure::Config msg;
  for (const auto& e : group.entries()) {
    if (!e.live) continue;
    const common::SettingValue v = e.current();
    const std::string name = tuningName(e.info.key);
    if (v.kind == K::Bool) {
      dynamic_reconfigure::BoolParameter p;
      p.name = name, p.value = v.flag;
      msg.bools.push_back(p);
    } else if (v.kind == K::Int) {
      dynamic_reconfigure::IntParameter p;
      p.name = name, p.value = static_cast<int>(v.integer);
      msg.ints.push_back(p);
    } else if (v.kind == K::Double) {
      dynamic_reconfigure::DoubleParameter p;
      p.name = name, p.value = v.real;
      msg.doubles.push_back(p);
    } else {
      dynamic_reconfigure::StrParameter p;
      p.name = name, p.value = v.text;
      msg.strs.push_back(p);
    }
  }
  return msg;
}

void applyTuningMessage(const dynamic_reconfigure::Config& msg, common::SettingGroup& group,
                        const std::string& source) {
  auto set = [&](const std::string& name, const common::SettingValue& value) {
    for (const auto& e : group.entries())
      if (e.live && tuningName(e.info.key) == name) return group.set(e.info.key, value, source);
    throw common::SettingError(source + ": '" + name + "' is no live setting of the " + group.name() + " settings");
  };
  for (const auto& p : msg.bools) set(p.name, common::SettingValue::ofBool(p.value));
  for (const auto& p : msg.ints) set(p.name, common::SettingValue::ofInt(p.value));
  for (const auto& p : msg.doubles) set(p.name, common::SettingValue::ofDouble(p.value));
  for (const auto& p : msg.strs) set(p.name, common::SettingValue::ofText(p.value));
}

std::string tuningMismatch(const common::SettingGroup& group, const std::vector<std::string>& names) {
  std::vector<std::string> live;
  for (const auto& e : group.entries())
    if (e.live) live.push_back(tuningName(e.info.key));
  std::string out;
  for (const auto& n : live)
    if (std::find(names.begin(), names.end(), n) == names.end()) out += " " + n + " (not in the Config type)";
  for (const auto& n : names)
    if (std::find(live.begin(), live.end(), n) == live.end()) out += " " + n + " (no live setting)";
  return out.empty() ? "" : "dynamic_reconfigure type and live settings of " + group.name() + " differ:" + out +
                                "; rebuild the package";
}

}  // namespace gesture_learning
