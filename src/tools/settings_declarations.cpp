// settings_declarations GROUP: prints the live settings of a C++ settings group (markLive) as YAML, the table the
// build hands to cfg/<Group>Tuning.cfg so that the dynamic_reconfigure parameters are made from the one
// declaration (common/settings.h: liveSettingsYaml). Groups: perception.
#include "gesture_learning/common/cli.h"
#include "gesture_learning/vision/options.h"

#include <cstdio>
#include <iostream>
#include <string>

namespace {

const char* kUsage =
    "usage: settings_declarations GROUP\n"
    "Prints the live settings (the ones dynamic_reconfigure may change) of the C++ settings group GROUP as YAML:\n"
    "key, type, default, unit, doc, min, max, choices. The build writes it for cfg/*.cfg. GROUP: perception.\n";

}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  if (argc != 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string group = argv[1];
  if (group == "perception") {
    gesture_learning::vision::PerceptionOptions o;
    std::cout << gesture_learning::common::liveSettingsYaml(gesture_learning::vision::perceptionSettings(o));
    return 0;
  }
  std::fprintf(stderr, "settings_declarations: unknown group '%s' (known: perception)\n", group.c_str());
  return 2;
}
