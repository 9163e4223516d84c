#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/ros/tuning.h"

#include <ros/package.h>
#include <ros/param.h>

#include <stdexcept>

#include <map>

namespace gesture_learning {

common::SettingValue toSettingValue(const XmlRpc::XmlRpcValue& value) {
  using common::SettingValue;
  XmlRpc::XmlRpcValue v = value;  // XmlRpcValue's accessors are not const
  SettingValue out;
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return SettingValue::ofBool(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt: return SettingValue::ofInt(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return SettingValue::ofDouble(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString: return SettingValue::ofText(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray:
      out.kind = SettingValue::Kind::List;
      for (int i = 0; i < v.size(); ++i) out.items.push_back(toSettingValue(v[i]));
      return out;
    case XmlRpc::XmlRpcValue::TypeStruct:
      out.kind = SettingValue::Kind::Map;
      for (auto& kv : v) out.fields.emplace_back(kv.first, toSettingValue(kv.second));
      return out;
    default:
      return out;
  }
}

void readSettingsParams(const ParamLeaves& leaves, const std::string& source, common::SettingGroup& group) {
  std::map<std::string, common::SettingValue> maps;  // map setting -> its entries, gathered from the leaves
  for (const auto& [key, value] : leaves) {
    const common::SettingGroup::Entry* owner = group.owner(key);
    if (owner && owner->info.key != key) {
      common::SettingValue& m = maps[owner->info.key];
      m.kind = common::SettingValue::Kind::Map;
      m.fields.emplace_back(key.substr(owner->info.key.size() + 1), toSettingValue(value));
    } else {
      group.set(key, toSettingValue(value), source);  // an unknown key is refused here, with the closest known one
    }
  }
  for (const auto& [key, value] : maps) group.set(key, value, source);
}

void readSettingsParams(const ros::NodeHandle& pnh, common::SettingGroup& group) {
  const std::string ns = pnh.getNamespace(), source = "ROS parameters of " + ns;
  std::vector<std::string> names;
  if (!ros::param::getParamNames(names))
    throw common::SettingError(source + ": cannot list the parameter server's parameters");
  ParamLeaves leaves;
  for (const std::string& name : names) {
    if (name.size() <= ns.size() + 1 || name.compare(0, ns.size() + 1, ns + "/") != 0) continue;
    // the dynamic_reconfigure server's own copy of the live values (ros/tuning.h), written by it, not a setting
    if (name.compare(ns.size() + 1, std::string::npos, std::string(kTuningNamespace) + "/", 0,
                     std::string(kTuningNamespace).size() + 1) == 0)
      continue;
    XmlRpc::XmlRpcValue v;
    if (pnh.getParam(name, v)) leaves.emplace_back(name.substr(ns.size() + 1), v);
  }
  readSettingsParams(leaves, source, group);
}

void readLayeredSettings(const std::string& config_file, const ParamLeaves& overrides,
                         const std::string& overrides_source, common::SettingGroup& group) {
  if (!config_file.empty()) common::readSettingsFile(config_file, group);
  readSettingsParams(overrides, overrides_source, group);
}

std::string packagePath(const std::string& relative) {
  const std::string root = ros::package::getPath("gesture_learning");
  if (root.empty())
    throw std::runtime_error("cannot find package gesture_learning for its file " + relative +
                             " (not on ROS_PACKAGE_PATH: source the workspace's setup.bash, or pass the file)");
  return root + "/" + relative;
}

}  // namespace gesture_learning
