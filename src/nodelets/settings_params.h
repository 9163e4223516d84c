// The ROS door of common/settings.h: a nodelet's private parameters read through its settings group.
#pragma once

#include "gesture_learning/common/settings.h"

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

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
// Keys not on the server keep their values.
void readSettingsParams(const ros::NodeHandle& pnh, common::SettingGroup& group);

}  // namespace gesture_learning
