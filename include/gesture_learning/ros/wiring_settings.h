// Settings of the two wiring nodelets that prove zero-copy image transport (TestPattern publishes, ImageCopyCheck
// consumes), declared once like every other group; their tables are in docs/PERCEPTION.md.
#pragma once

#include "gesture_learning/common/settings.h"

namespace gesture_learning {

struct TestPatternOptions {
  int width = 320;     // px
  int height = 240;    // px
  double rate = 30.0;  // Hz, wall time
};
common::SettingGroup testPatternSettings(TestPatternOptions& o);

struct ImageCopyCheckOptions {
  bool copy_images = false;  // cv_bridge::toCvCopy instead of toCvShare: lets a test see the check catch a copy
};
common::SettingGroup imageCopyCheckSettings(ImageCopyCheckOptions& o);

}  // namespace gesture_learning
