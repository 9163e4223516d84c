// The ROS side of the package, part 2: parameters. A nodelet's private parameters read through its settings group
// (common/settings.h), and the way a launch file layers them (a config file, then single <param>s on top) for the
// offline tools that must configure the core exactly as the launched nodelet is.
#pragma once

#include "gesture_learning/common/settings.h"

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace gesture_learning {

// Parameters by key relative to the private namespace, one per leaf, as the master lists them and roslaunch sets
// them (a map setting's entries are leaves: rest_posture/LElbowRoll).
using ParamLeaves = std::vector<std::pair<std::string, XmlRpc::XmlRpcValue>>;

// An XmlRpc value as a setting value; XmlRpc types no setting has (dates, binary data) become Null, which every
// setting refuses.
common::SettingValue toSettingValue(const XmlRpc::XmlRpcValue& v);

// Sets every leaf through `group`: a leaf no declaration covers, a value of another XmlRpc type (a bool for an
// int, text for a number) or out of range is refused. Throws common::SettingError "<source>: key 'K' ...".
void readSettingsParams(const ParamLeaves& leaves, const std::string& source, common::SettingGroup& group);

// The same for the private parameters of `pnh` on the parameter server; the source is "ROS parameters of <ns>".
// Keys not on the server keep their values; ~tuning/ (the dynamic_reconfigure server's, ros/tuning.h) is skipped.
void readSettingsParams(const ros::NodeHandle& pnh, common::SettingGroup& group);

// How every nodelet reads its settings: `pnh`'s private parameters into `options` through the group
// `declare(options)` returns, then `check(options, source)` for the rules between keys (may be empty). Returns ""
// or why the settings were refused, for the nodelet to log before it stays idle (a nodelet never throws).
template <class Options>
std::string nodeletSettingsProblem(const ros::NodeHandle& pnh, Options& options,
                                   common::SettingGroup (*declare)(Options&),
                                   const std::function<void(const Options&, const std::string&)>& check = {}) {
  try {
    common::SettingGroup group = declare(options);
    readSettingsParams(pnh, group);
    if (check) check(options, "ROS parameters of " + pnh.getNamespace());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// What `<rosparam command="load" file="config_file"/>` followed by `<param name=K value=V/>` for each override gives
// the nodelet, without a parameter server: the file through the group's YAML reader (errors name the file), then
// each override through readSettingsParams (errors name `overrides_source`, e.g. "extract_dataset options").
// "" as config_file: the overrides alone, on the declared defaults.
void readLayeredSettings(const std::string& config_file, const ParamLeaves& overrides,
                         const std::string& overrides_source, common::SettingGroup& group);

// The package's own file `relative` ("config/perception.yaml") where ROS finds the package (ros::package::getPath:
// the source space, the devel space or an install). Throws std::runtime_error naming the file when the package is
// not on ROS_PACKAGE_PATH.
std::string packagePath(const std::string& relative);

}  // namespace gesture_learning
