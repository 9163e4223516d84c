// The nodelets' ROS parameter reader (gesture_learning/ros/settings_params.h): XmlRpc values of the wrong type
// and unknown private parameters are refused with the node and key named; and every launch file's and rostest file's
// parameters of this package's nodelets, as roslaunch would set them (launch_nodelet_params.py), pass the readers.
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/ros/wiring_settings.h"
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/vision/options.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#ifndef GL_SOURCE_DIR
#error "GL_SOURCE_DIR must be the package's source folder"
#endif

namespace fs = std::filesystem;
namespace common = gesture_learning::common;
namespace rec = gesture_learning::recognition;
namespace sim = gesture_learning::sim;
namespace vision = gesture_learning::vision;
using gesture_learning::ParamLeaves;
using gesture_learning::readSettingsParams;
using XmlRpc::XmlRpcValue;

namespace {

const std::string kSource = GL_SOURCE_DIR;

// Reads `leaves` as the parameters of nodelet `type`; "" or the error.
std::string readAs(const std::string& type, const ParamLeaves& leaves, const std::string& node) {
  try {
    if (type == "Simulator") {
      sim::SimSettings s;
      common::SettingGroup g = sim::simSettings(s);
      readSettingsParams(leaves, node, g);
      sim::validateSimConfig(s.world, node);
    } else if (type == "Perception") {
      vision::PerceptionOptions o;
      common::SettingGroup g = vision::perceptionSettings(o);
      readSettingsParams(leaves, node, g);
      vision::validate(o);
    } else if (type == "Recognition") {
      rec::RecognitionConfig c;
      common::SettingGroup g = rec::recognitionSettings(c);
      readSettingsParams(leaves, node, g);
    } else if (type == "TestPattern") {
      gesture_learning::TestPatternOptions o;
      common::SettingGroup g = gesture_learning::testPatternSettings(o);
      readSettingsParams(leaves, node, g);
    } else if (type == "ImageCopyCheck") {
      gesture_learning::ImageCopyCheckOptions o;
      common::SettingGroup g = gesture_learning::imageCopyCheckSettings(o);
      readSettingsParams(leaves, node, g);
    } else {
      return "unknown nodelet type " + type + ": give it a settings group";
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void expectRefused(const std::string& type, const ParamLeaves& leaves, const std::vector<std::string>& parts) {
  const std::string what = readAs(type, leaves, "ROS parameters of /x/node");
  ASSERT_FALSE(what.empty()) << type << " accepted the parameters";
  EXPECT_NE(what.find("/x/node"), std::string::npos) << what;
  for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
}

TEST(SettingsParams, WrongXmlRpcTypesAreRefused) {
  expectRefused("Simulator", {{"image_width", XmlRpcValue(true)}}, {"'image_width'", "must be an int, got bool true"});
  expectRefused("Simulator", {{"distance", XmlRpcValue("far")}}, {"'distance'", "must be a number, got text 'far'"});
  expectRefused("Simulator", {{"rest_posture/LElbowRoll", XmlRpcValue("bent")}}, {"'rest_posture'", "LElbowRoll"});
  expectRefused("Perception", {{"motion/history", XmlRpcValue(5.5)}}, {"'motion/history'", "got double 5.5"});
  expectRefused("Perception", {{"detector/require_torso", XmlRpcValue(1)}}, {"'detector/require_torso'", "bool"});
  expectRefused("Recognition", {{"min_frames", XmlRpcValue(true)}}, {"'min_frames'", "must be an int, got bool"});
  expectRefused("Recognition", {{"affinity/sigma", XmlRpcValue("0.1")}}, {"'affinity/sigma'", "text '0.1'"});
}

TEST(SettingsParams, UnknownPrivateParametersAreRefused) {
  expectRefused("Simulator", {{"image_widht", XmlRpcValue(320)}}, {"'image_widht'", "'image_width'"});
  expectRefused("Perception", {{"detector/tpye", XmlRpcValue("haar")}}, {"'detector/tpye'", "'detector/type'"});
  expectRefused("Recognition", {{"nodelet/detector_file", XmlRpcValue("d.yaml")}},
                {"'nodelet/detector_file'", "'nodelet/detectors_file'"});
}

TEST(SettingsParams, GoodParametersAreRead) {
  sim::SimSettings s;
  common::SettingGroup g = sim::simSettings(s);
  readSettingsParams({{"real_time_factor", XmlRpcValue(0)}, {"rest_posture/LElbowRoll", XmlRpcValue(-0.5)},
                      {"rest_posture/RElbowRoll", XmlRpcValue(1)}, {"seed", XmlRpcValue(9)}},
                     "test", g);
  EXPECT_EQ(s.nodelet.real_time_factor, 0.0);
  EXPECT_EQ(s.world.rest_posture.size(), 2u);
  EXPECT_EQ(s.world.rest_posture.at("RElbowRoll"), 1.0);
  EXPECT_EQ(s.world.seed, 9u);
}

// Runs the helper on one launch file; the nodelets it finds as [type, node, {key: value}].
XmlRpcValue launchNodelets(const std::string& file, const std::string& args) {
  const std::string cmd = "/usr/bin/python3 " + kSource + "/test/cpp/launch_nodelet_params.py " + file + " " + args;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return XmlRpcValue();
  std::string xml;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe.get())) > 0;) xml.append(buf, n);
  XmlRpcValue v;
  int offset = static_cast<int>(xml.find("<value>"));
  if (offset < 0 || !v.fromXml(xml, &offset)) return XmlRpcValue();
  return v;
}

TEST(SettingsParams, EveryLaunchFilesNodeletParametersPass) {
  // Arguments a file requires (it has no default for them).
  const std::map<std::string, std::string> required = {{"perception.launch", "manager:=/manager"},
                                                       {"playback.launch", "bag:=/tmp/none.bag"}};
  // Launches that set a bad value on purpose (fault tests): the reader must refuse exactly that.
  const std::map<std::string, std::string> refused = {
      {"experiment_no_simulator.test: node /simulator", "key 'camera_rate' must be [0.1, 1000] Hz, got -30"}};
  std::map<std::string, int> seen;
  std::vector<fs::path> files;
  for (const auto& dir : {"launch", "test/rostest"})
    for (const auto& e : fs::directory_iterator(kSource + "/" + dir))
      if (e.path().extension() == ".launch" || e.path().extension() == ".test") files.push_back(e.path());
  ASSERT_GT(files.size(), 10u);
  for (const fs::path& f : files) {
    const auto args = required.find(f.filename().string());
    XmlRpcValue nodelets = launchNodelets(f.string(), args == required.end() ? "" : args->second);
    ASSERT_EQ(nodelets.getType(), XmlRpcValue::TypeArray) << "roslaunch could not load " << f;
    for (int i = 0; i < nodelets.size(); ++i) {
      const std::string type = nodelets[i][0], node = nodelets[i][1];
      ParamLeaves leaves;
      for (auto& kv : nodelets[i][2]) leaves.emplace_back(kv.first, kv.second);
      const std::string where = f.filename().string() + ": node " + node;
      const auto bad = refused.find(where);
      const std::string problem = readAs(type, leaves, where);
      if (bad == refused.end()) EXPECT_EQ(problem, "");
      else EXPECT_NE(problem.find(bad->second), std::string::npos) << where << ": " << problem;
      ++seen[type];
    }
  }
  for (const char* type : {"Simulator", "Perception", "Recognition", "TestPattern", "ImageCopyCheck"})
    EXPECT_GT(seen[type], 0) << type;
}

}  // namespace
