// Every settings group (common/settings.h) through its readers: config/*.yaml loads, a misspelt key and a value of
// the wrong type are refused with the file and the key named, and the settings tables in docs/ are the groups'.
#include "gesture_learning/common/settings.h"
#include "gesture_learning/common/text_file.h"
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/ros/wiring_settings.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/vision/options.h"
#include "temp_dir_test.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#ifndef GL_SOURCE_DIR
#error "GL_SOURCE_DIR must be the package's source folder"
#endif

namespace fs = std::filesystem;
namespace common = gesture_learning::common;
namespace rec = gesture_learning::recognition;
namespace sim = gesture_learning::sim;
namespace vision = gesture_learning::vision;

namespace {

const std::string kSource = GL_SOURCE_DIR;

// One C++ settings group: its file, its reader (as the tools call it) and the doc that holds its table.
struct Group {
  std::string file;  // under config/
  std::function<void(const std::string&)> read;
  std::string doc;   // under docs/
  std::function<std::string(const std::string&)> table;  // the doc with the group's table put in
};

std::vector<Group> groups() {
  return {
      {"sim.yaml", [](const std::string& p) { sim::loadSimSettings(p); }, "SIMULATOR.md",
       [](const std::string& doc) {
         sim::SimSettings s;
         return common::withSettingsTable(doc, sim::simSettings(s));
       }},
      {"perception.yaml", [](const std::string& p) { vision::loadOptionsFile(p); }, "PERCEPTION.md",
       [](const std::string& doc) {
         vision::PerceptionOptions o;
         return common::withSettingsTable(doc, vision::perceptionSettings(o));
       }},
      {"recognition.yaml", [](const std::string& p) { rec::loadRecognitionConfig(p); }, "RECOGNITION.md",
       [](const std::string& doc) {
         rec::RecognitionConfig c;
         return common::withSettingsTable(doc, rec::recognitionSettings(c));
       }},
  };
}

// Every key of a YAML file as the settings path "section/name" of its leaves (a map setting's entries included).
void leafKeys(const YAML::Node& node, const std::string& prefix, std::set<std::string>& out) {
  if (!node.IsMap()) {
    out.insert(prefix);
    return;
  }
  for (const auto& kv : node)
    leafKeys(kv.second, prefix.empty() ? kv.first.as<std::string>() : prefix + "/" + kv.first.as<std::string>(), out);
}

// The settings a file sets to their declared default: a second copy of that default, which a config file must not
// hold (each default is written once, in its declaration).
template <class Config>
std::vector<std::string> keysAtDefault(const std::string& path,
                                       const std::function<common::SettingGroup(Config&)>& declare) {
  Config defaults, read;
  const common::SettingGroup declared = declare(defaults);
  {
    common::SettingGroup reader = declare(read);
    common::readSettingsFile(path, reader);
  }
  const common::SettingGroup now = declare(read);  // value_text = the values the file gave
  std::set<std::string> leaves, keys;
  const YAML::Node root = YAML::LoadFile(path);
  if (root.IsMap()) leafKeys(root, "", leaves);
  for (const std::string& leaf : leaves)
    if (const common::SettingGroup::Entry* e = declared.owner(leaf)) keys.insert(e->info.key);
  std::vector<std::string> repeated;
  for (const std::string& key : keys)
    if (declared.find(key)->value_text == now.find(key)->value_text) repeated.push_back(key);
  return repeated;
}

// Groups with a docs table but no config file: the wiring nodelets', set only as <param>s in launch files.
std::vector<Group> docOnlyGroups() {
  return {
      {"", nullptr, "PERCEPTION.md",
       [](const std::string& doc) {
         gesture_learning::TestPatternOptions o;
         return common::withSettingsTable(doc, gesture_learning::testPatternSettings(o));
       }},
      {"", nullptr, "PERCEPTION.md",
       [](const std::string& doc) {
         gesture_learning::ImageCopyCheckOptions o;
         return common::withSettingsTable(doc, gesture_learning::imageCopyCheckSettings(o));
       }},
  };
}

class Settings : public gesture_learning::test_util::TempDirTest {
 protected:

  // The reader of group `file` refuses `text` with a message holding the file and every one of `parts`.
  void expectRefused(const std::string& file, const std::string& text, const std::vector<std::string>& parts) {
    const std::string path = write(file, text);
    for (const Group& g : groups()) {
      if (g.file != file) continue;
      try {
        g.read(path);
        ADD_FAILURE() << file << " accepted:\n" << text;
      } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path), std::string::npos) << what;
        for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
      }
      return;
    }
    ADD_FAILURE() << "no group reads " << file;
  }

};

TEST_F(Settings, ShippedConfigFilesLoad) {
  // Every config/*.yaml is either a C++ settings group's (read here) or read by another reader, named here, so a new
  // file must be placed in one or the other.
  const std::set<std::string> others = {"learning.yaml", "evolution.yaml", "experiment.yaml",  // Python (issue #21)
                                        "primitives.yaml"};  // a data file (sim/primitives.h), not settings
  std::set<std::string> read;
  for (const auto& entry : fs::directory_iterator(kSource + "/config")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".yaml") continue;
    bool found = false;
    for (const Group& g : groups()) {
      if (g.file != name) continue;
      found = true;
      EXPECT_NO_THROW(g.read(entry.path().string())) << name;
      read.insert(name);
    }
    EXPECT_TRUE(found || others.count(name)) << "config/" << name << " belongs to no reader this test knows";
  }
  EXPECT_EQ(read.size(), groups().size());
}

TEST_F(Settings, ConfigFilesHoldOnlyValuesThatDifferFromTheDeclarations) {
  const auto check = [](const std::string& file, const std::vector<std::string>& repeated) {
    std::string keys;
    for (const auto& k : repeated) keys += " " + k;
    EXPECT_TRUE(repeated.empty()) << "config/" << file << " repeats the declared default of" << keys;
  };
  check("sim.yaml", keysAtDefault<sim::SimSettings>(kSource + "/config/sim.yaml", sim::simSettings));
  check("perception.yaml",
        keysAtDefault<vision::PerceptionOptions>(kSource + "/config/perception.yaml", vision::perceptionSettings));
  check("recognition.yaml",
        keysAtDefault<rec::RecognitionConfig>(kSource + "/config/recognition.yaml", rec::recognitionSettings));
  // The check itself: a file that sets a default is caught.
  const std::string copy = write("sim.yaml", "distance: 1.0\nseed: 2\n");
  EXPECT_EQ(keysAtDefault<sim::SimSettings>(copy, sim::simSettings), std::vector<std::string>{"distance"});
}

TEST_F(Settings, MisspeltKeysAreRefusedWithTheClosestKey) {
  expectRefused("sim.yaml", "image_widht: 320\n", {"unknown key 'image_widht'", "did you mean 'image_width'"});
  expectRefused("sim.yaml", "real_time_factr: 2\n", {"'real_time_factr'", "'real_time_factor'"});  // nodelet key
  expectRefused("perception.yaml", "detector:\n  tpye: haar\n", {"unknown key 'detector/tpye'", "'detector/type'"});
  expectRefused("perception.yaml", "detectr:\n  type: haar\n", {"unknown key 'detectr'"});  // a misspelt section
  expectRefused("recognition.yaml", "affinity:\n  sigmaa: 0.1\n", {"unknown key 'affinity/sigmaa'", "'affinity/sigma'"});
  expectRefused("recognition.yaml", "nodelet:\n  marker_frme: x\n", {"'nodelet/marker_frme'", "'nodelet/marker_frame'"});
}

TEST_F(Settings, WrongTypesAreRefused) {
  // a bool for an int, text for a number, a double for an int, an int for a bool, a number for text, a map for a number
  expectRefused("sim.yaml", "image_width: true\n", {"'image_width'", "must be an int, got bool true"});
  expectRefused("sim.yaml", "distance: far\n", {"'distance'", "must be a number, got text 'far'"});
  expectRefused("sim.yaml", "seed: -1\n", {"'seed'", "must be an int in [0, 4294967295]"});
  expectRefused("sim.yaml", "rest_posture:\n  LElbowRoll: bent\n", {"'rest_posture'", "LElbowRoll"});
  expectRefused("perception.yaml", "motion:\n  history: 5.5\n", {"'motion/history'", "must be an int, got double 5.5"});
  expectRefused("perception.yaml", "detector:\n  require_torso: 1\n", {"'detector/require_torso'", "must be a bool"});
  expectRefused("perception.yaml", "motion:\n  own_robot: 3\n", {"'motion/own_robot'", "must be text, got int 3"});
  expectRefused("recognition.yaml", "min_frames: yes\n", {"'min_frames'", "must be an int, got bool true"});
  expectRefused("recognition.yaml", "affinity:\n  threshold: abc\n", {"'affinity/threshold'", "text 'abc'"});
  expectRefused("recognition.yaml", "affinity: 3\n", {"'affinity'"});
  expectRefused("recognition.yaml", "nodelet:\n  expected_class_names: [hit, 3]\n",
                {"'nodelet/expected_class_names'", "int 3 at index 1"});
  // rosparam (PyYAML) reads 1e-6 as text, so the YAML reader must too: both refuse it the same way
  expectRefused("sim.yaml", "ik_tolerance: 1e-6\n", {"'ik_tolerance'", "text '1e-6'"});
}

TEST_F(Settings, OutOfRangeValuesAreRefused) {
  expectRefused("sim.yaml", "distance: 0.1\n", {"'distance'", "must be (0.2, 20] m, got 0.1"});
  expectRefused("sim.yaml", "camera_rate: 200\nphysics_rate: 100\n", {"'camera_rate'", "physics_rate"});
  expectRefused("perception.yaml", "segmenter:\n  mode: guess\n", {"'segmenter/mode'", "one of motion, oracle"});
  expectRefused("perception.yaml", "detector:\n  scale_step: 1.0\n", {"'detector/scale_step'", "> 1"});
  expectRefused("recognition.yaml", "affinity: {sigma: 0}\n", {"'affinity/sigma'", "> 0"});
  expectRefused("recognition.yaml", "min_frames: 0\n", {"'min_frames'", ">= 1"});
  expectRefused("recognition.yaml", "dtw: {band_fraction: -1}\n", {"'dtw/band_fraction'"});
}

TEST_F(Settings, ValuesAreReadAsTyped) {
  const sim::SimSettings s = sim::loadSimSettings(
      write("sim.yaml", "distance: 2\nseed: 7\nrandomise: on\nrest_posture: {LElbowRoll: -0.5, RElbowRoll: 1}\n"
                        "real_time_factor: 0\nprimitives_file: /tmp/p.yaml\n"));
  EXPECT_EQ(s.world.distance, 2.0);  // an int for a double is a number
  EXPECT_EQ(s.world.seed, 7u);
  EXPECT_TRUE(s.world.randomise);  // YAML 1.1, as rosparam reads it
  EXPECT_EQ(s.world.rest_posture.at("RElbowRoll"), 1.0);
  EXPECT_EQ(s.nodelet.real_time_factor, 0.0);
  EXPECT_EQ(s.nodelet.primitives_file, "/tmp/p.yaml");
  EXPECT_EQ(s.world.image_width, sim::SimConfig{}.image_width);  // missing keys keep their defaults
  const vision::PerceptionOptions o =
      vision::loadOptionsFile(write("perception.yaml", "detector:\n  hog_svm_file: \"\"\n  type: haar\n"));
  EXPECT_EQ(o.detector.type, "haar");
  EXPECT_EQ(o.detector.hog_svm_file, "");
  EXPECT_NO_THROW(rec::loadRecognitionConfig(write("recognition.yaml", "")));  // an empty file sets nothing
}

TEST_F(Settings, DefaultsLieInTheirOwnRanges) {
  sim::SimSettings s;
  EXPECT_NO_THROW(sim::simSettings(s).validate("sim defaults"));
  vision::PerceptionOptions o;
  EXPECT_NO_THROW(vision::validate(o));
  rec::RecognitionConfig c;
  EXPECT_NO_THROW(rec::recognitionSettings(c).validate("recognition defaults"));
}

// The docs' settings tables are written from the groups: GL_WRITE_SETTINGS_DOCS=1 rewrites them, otherwise any
// difference fails (the code changed, the docs did not).
TEST_F(Settings, DocsTablesAreTheGroups) {
  const bool write_docs = std::getenv("GL_WRITE_SETTINGS_DOCS") != nullptr;
  std::vector<Group> all = groups();
  for (Group& g : docOnlyGroups()) all.push_back(std::move(g));
  for (const Group& g : all) {
    const std::string path = kSource + "/docs/" + g.doc;
    const std::string doc = common::readTextFile(path);
    const std::string expected = g.table(doc);
    if (write_docs && expected != doc) {
      std::ofstream(path) << expected;
      continue;
    }
    EXPECT_EQ(doc, expected) << path << " has another settings table than the code; rerun with "
                                        "GL_WRITE_SETTINGS_DOCS=1 to rewrite it";
  }
}

}  // namespace

namespace {

// The table the build hands to cfg/PerceptionTuning.cfg (issue #25): exactly the live settings, each with its
// declared default and its range made closed, so the dynamic_reconfigure parameters are the declarations.
TEST(LiveSettings, TheCfgTableIsTheDeclarations) {
  vision::PerceptionOptions o;
  const common::SettingGroup g = vision::perceptionSettings(o);
  const YAML::Node table = YAML::Load(common::liveSettingsYaml(g));
  ASSERT_TRUE(table.IsSequence());
  std::set<std::string> keys;
  for (const auto& row : table) keys.insert(row["key"].as<std::string>());
  std::set<std::string> live;
  for (const auto& e : g.entries())
    if (e.live) live.insert(e.info.key);
  EXPECT_EQ(keys, live);
  EXPECT_GE(live.size(), 10u);
  for (const auto& row : table) {
    const std::string key = row["key"].as<std::string>();
    if (key == "segmenter/start_threshold") {  // double in [0, 1]
      EXPECT_EQ(row["type"].as<std::string>(), "double");
      EXPECT_EQ(row["default"].as<double>(), vision::SegmenterOptions{}.start_threshold);
      EXPECT_EQ(row["min"].as<double>(), 0.0);
      EXPECT_EQ(row["max"].as<double>(), 1.0);
      EXPECT_EQ(row["unit"].as<std::string>(), "subject region");
    } else if (key == "feedback_light/min_lit_fraction") {  // (0, 1]: the open end is the nearest value inside
      EXPECT_GT(row["min"].as<double>(), 0.0);
      EXPECT_LT(row["min"].as<double>(), 1e-300);
      EXPECT_EQ(row["max"].as<double>(), 1.0);
    } else if (key == "detector/hold_frames") {  // int >= 0
      EXPECT_EQ(row["type"].as<std::string>(), "int");
      EXPECT_EQ(row["default"].as<int>(), vision::DetectorOptions{}.hold_frames);
      EXPECT_EQ(row["min"].as<int>(), 0);
      EXPECT_FALSE(row["max"]);
    }
  }
}

TEST(LiveSettings, OnlyDeclaredScalarsCanBeLive) {
  vision::PerceptionOptions o;
  common::SettingGroup g = vision::perceptionSettings(o);
  EXPECT_THROW(g.markLive({"segmenter/no_such_key"}), std::logic_error);
  rec::RecognitionConfig c;
  common::SettingGroup r = rec::recognitionSettings(c);
  for (const auto& e : r.entries())
    if (e.type == common::SettingType::TextList) {
      EXPECT_THROW(r.markLive({e.info.key}), std::logic_error) << e.info.key;
      break;
    }
}

}  // namespace
