#include "gesture_learning/vision/feedback_light.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

namespace gesture_learning::vision {

FeedbackLightReading FeedbackLightDetector::read(const cv::Mat& image, bool rgb, const SubjectDetection& s) const {
  FeedbackLightReading out;
  if (image.channels() != 3 || image.depth() != CV_8U) return out;
  const FeedbackLightOptions& o = options_;
  const cv::Rect all(0, 0, image.cols, image.rows);
  std::vector<cv::Rect> regions;
  if (s.found) {
    const double m = o.region_margin * s.head.height;
    for (const cv::Rect2d& b : {s.head, s.torso}) {
      const cv::Rect r = cv::Rect(static_cast<int>(b.x - m), static_cast<int>(b.y - m),
                                  static_cast<int>(b.width + 2 * m), static_cast<int>(b.height + 2 * m)) & all;
      if (r.area() > 0) regions.push_back(r);
    }
    if (regions.size() == 2 && (regions[0] & regions[1]).area() > 0) {  // count overlapping pixels once
      regions[1] = cv::Rect(regions[1].x, std::max(regions[1].y, regions[0].y + regions[0].height), regions[1].width,
                            regions[1].y + regions[1].height - std::max(regions[1].y, regions[0].y + regions[0].height));
      if (regions[1].height <= 0) regions.pop_back();
    }
  } else {
    regions.push_back(all);  // nobody found: any lit LED in view still teaches
  }
  cv::Mat hsv;
  for (const cv::Rect& r : regions) {
    cv::cvtColor(image(r), hsv, rgb ? cv::COLOR_RGB2HSV : cv::COLOR_BGR2HSV);
    out.searched_pixels += r.area();
    for (int y = 0; y < hsv.rows; ++y) {
      const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
      for (int x = 0; x < hsv.cols; ++x) {
        const cv::Vec3b& p = row[x];
        if (p[1] < o.min_saturation || p[2] < o.min_value) continue;
        if (p[0] <= o.red_hue_max || p[0] >= o.red_hue_min_wrap)
          ++out.red_pixels;
        else if (p[0] >= o.green_hue_min && p[0] <= o.green_hue_max)
          ++out.green_pixels;
      }
    }
  }
  const int lit = out.red_pixels + out.green_pixels;
  out.lit_fraction = out.searched_pixels > 0 ? static_cast<double>(lit) / out.searched_pixels : 0.0;
  if (out.lit_fraction < o.min_lit_fraction) {
    out.colour = LedColour::Off;
    out.confidence = std::clamp(1.0 - out.lit_fraction / o.min_lit_fraction, 0.5, 1.0);
  } else {
    const bool red = out.red_pixels >= out.green_pixels;
    out.colour = red ? LedColour::Red : LedColour::Green;
    const double purity = static_cast<double>(std::max(out.red_pixels, out.green_pixels)) / lit;
    out.confidence = purity * std::min(1.0, out.lit_fraction / o.full_lit_fraction);
  }
  return out;
}

}  // namespace gesture_learning::vision
