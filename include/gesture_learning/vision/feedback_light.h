// Feedback light: the colour of the observed robot's LEDs (eyes, chest) as this camera sees it — the learner's
// only teacher. Counts saturated bright red and green pixels in HSV around the detected head and torso.
#pragma once

#include "gesture_learning/vision/options.h"
#include "gesture_learning/vision/subject_detector.h"
#include "gesture_learning/vision/synthetic_figure.h"  // LedColour

#include <opencv2/core.hpp>

namespace gesture_learning::vision {

struct FeedbackLightReading {
  LedColour colour = LedColour::Off;
  double confidence = 0;    // 0..1
  double lit_fraction = 0;  // lit pixels / searched pixels
  int red_pixels = 0, green_pixels = 0, searched_pixels = 0;
};

class FeedbackLightDetector {
 public:
  explicit FeedbackLightDetector(FeedbackLightOptions options) : options_(options) {}
  // image: 8-bit 3-channel, `rgb` = channel order; grey images give Off with confidence 0.
  FeedbackLightReading read(const cv::Mat& image, bool rgb, const SubjectDetection& subject) const;
  void setOptions(const FeedbackLightOptions& options) { options_ = options; }

 private:
  FeedbackLightOptions options_;
};

}  // namespace gesture_learning::vision
