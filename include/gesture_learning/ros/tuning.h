// The ROS side of live tuning: a settings group's live settings (common/settings.h, markLive) as a
// dynamic_reconfigure Config message and back. The nodelet's dynamic_reconfigure Config type is generated from the
// same declarations at build time (cfg/*.cfg through gesture_learning.tuning), so a parameter's name, type,
// default and range are the setting's; this converts values by name, generically, so no setting is listed twice.
#pragma once

#include "gesture_learning/common/settings.h"

#include <dynamic_reconfigure/Config.h>

#include <string>
#include <vector>

namespace gesture_learning {

// The private sub-namespace of a node's dynamic_reconfigure server (~tuning): its parameters there are the
// server's copy of the live values, not settings, so the settings readers skip it.
inline const char* const kTuningNamespace = "tuning";

// The dynamic_reconfigure name of the setting `key`: '/' (and '.') as '_' (gesture_learning.tuning.tuning_name).
std::string tuningName(const std::string& key);

// The current values of the group's live settings, by tuning name.
dynamic_reconfigure::Config tuningMessage(const common::SettingGroup& group);

// Sets each value of `msg` through the group (type and range checked, SettingError naming `source` and the key).
// Names that are no live setting of the group are refused.
void applyTuningMessage(const dynamic_reconfigure::Config& msg, common::SettingGroup& group, const std::string& source);

// "" or what differs between the group's live settings and the generated Config type's parameter names `names`
// (a stale build): the nodelet says so instead of silently tuning nothing.
std::string tuningMismatch(const common::SettingGroup& group, const std::vector<std::string>& names);

}  // namespace gesture_learning
