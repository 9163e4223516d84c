#include "gesture_learning/ros/tool_perception.h"

#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/vision/options.h"

#include <filesystem>
#include <stdexcept>

namespace gesture_learning {

const char* const kToolPerceptionUsage =
    "         [--perception-config F (default config/perception.yaml)] [--detector F (default "
    "models/nao_detector.yaml)]\n"
    "         [--detector-type hog_svm|haar] [--segmentation motion|oracle]\n";

bool parseToolPerceptionFlag(const std::string& key, const std::string& value, ToolPerceptionArgs& a) {
  if (key == "--perception-config") a.config = value;
  else if (key == "--detector") a.detector = value;
  else if (key == "--detector-type") a.detector_type = value;
  else if (key == "--segmentation") {
    if (value != "motion" && value != "oracle")
      throw std::invalid_argument("--segmentation must be motion or oracle, not '" + value + "'");
    a.segmentation = value;
  } else {
    return false;
  }
  return true;
}

vision::PerceptionOptions toolPerceptionOptions(ToolPerceptionArgs a, const std::string& tool) {
  namespace fs = std::filesystem;
  if (a.config.empty()) a.config = packagePath("config/perception.yaml");
  if (a.detector.empty()) a.detector = packagePath("models/nao_detector.yaml");
  if (!fs::exists(a.config)) throw std::runtime_error(a.config + ": no such perception config (--perception-config)");
  if (!fs::exists(a.detector)) throw std::runtime_error(a.detector + ": no such detector file (--detector)");
  ParamLeaves launch_params = {{"detector/type", XmlRpc::XmlRpcValue(a.detector_type)},
                               {"detector/hog_svm_file", XmlRpc::XmlRpcValue(a.detector)},
                               {"segmenter/mode", XmlRpc::XmlRpcValue(a.segmentation)}};
  if (a.segmentation == "oracle")
    launch_params.emplace_back("segmenter/oracle_robot", XmlRpc::XmlRpcValue(a.oracle_robot));
  vision::PerceptionOptions o;
  common::SettingGroup settings = vision::perceptionSettings(o);
  readLayeredSettings(a.config, launch_params, tool + " options", settings);
  try {
    vision::validate(o);
  } catch (const common::SettingError& e) {
    throw common::SettingError(a.config + " with the " + tool + " options: " + e.what());
  }
  return o;
}

}  // namespace gesture_learning
