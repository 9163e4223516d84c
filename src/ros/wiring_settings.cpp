#include "gesture_learning/ros/wiring_settings.h"

namespace gesture_learning {

using common::Range;

common::SettingGroup testPatternSettings(TestPatternOptions& o) {
  common::SettingGroup g("test_pattern");
  g.add(o.width, {"width", "px", Range::closed(16, 4096), "image width"});
  g.add(o.height, {"height", "px", Range::closed(16, 4096), "image height"});
  g.add(o.rate, {"rate", "Hz", Range::closed(0.1, 1000), "frames per second of wall time"});
  return g;
}

common::SettingGroup imageCopyCheckSettings(ImageCopyCheckOptions& o) {
  common::SettingGroup g("image_copy_check");
  g.add(o.copy_images, {"copy_images", "", Range::any(),
                        "view images with cv_bridge::toCvCopy instead of toCvShare (to see the check catch a copy)"});
  return g;
}

}  // namespace gesture_learning
