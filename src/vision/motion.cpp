#include "gesture_learning/vision/motion.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace gesture_learning::vision {

MotionExtractor::MotionExtractor(MotionOptions options) : options_(options) { reset(); }

void MotionExtractor::reset() {
  // Shadow detection off: the subject's own shading must count as foreground (as in the original).
  mog_ = cv::createBackgroundSubtractorMOG2(options_.history, options_.var_threshold, false);
  mog_->setNMixtures(options_.mixtures);
  frames_ = 0;
  background_frame_ = -1000000;
  warming_up_ = true;
  // camera_motions_ survives a reset on purpose: it counts restarts over the extractor's life
  background_valid_ = false;
  open_kernel_.release();
}

const cv::Mat& MotionExtractor::apply(const cv::Mat& image, double stamp, bool frozen) {
  if (frames_ == 0) start_stamp_ = stamp;
  if (open_kernel_.empty()) {
    auto kernel = [&](double fraction) {
      const int k = std::max(1, static_cast<int>(fraction * image.cols + 0.5)) | 1;  // odd
      return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k));
    };
    open_kernel_ = kernel(options_.opening_fraction);
    close_kernel_ = options_.closing_fraction > 0 ? kernel(options_.closing_fraction) : cv::Mat();
  }
  warming_up_ = stamp - start_stamp_ < options_.warmup_s;
  const double rate = frozen && !warming_up_ ? 0.0
                     : warming_up_          ? 1.0 / static_cast<double>(frames_ + 1)
                                            : 1.0 / static_cast<double>(std::max(1, options_.history));
  if (!options_.colour && image.channels() == 3) cv::cvtColor(image, grey_, cv::COLOR_BGR2GRAY);  // order irrelevant
  const cv::Mat& input = (!options_.colour && image.channels() == 3) ? grey_ : image;
  mog_->apply(input, raw_, rate);
  ++frames_;
  // Ego-motion: when most of the image changed at once, the camera moved, not the subject. The old background
  // no longer lies under the pixels; start over from this frame (a new warm-up, during which nothing counts as
  // motion), instead of reporting the whole room as a moving limb for the next history frames.
  if (!warming_up_ && !frozen && cv::countNonZero(raw_) > options_.camera_motion_fraction * static_cast<double>(raw_.total())) {
    reset();
    start_stamp_ = stamp;
    mog_->apply(input, raw_, 1.0);
    frames_ = 1;
    warming_up_ = true;
    ++camera_motions_;
  }
  if (warming_up_) background_valid_ = false;  // the model changes fast while warming up
  cv::morphologyEx(raw_, foreground_, cv::MORPH_OPEN, open_kernel_);
  if (!close_kernel_.empty()) cv::morphologyEx(foreground_, foreground_, cv::MORPH_CLOSE, close_kernel_);
  if (warming_up_) foreground_.setTo(0);  // the model is not ready: nothing counts as motion yet
  return foreground_;
}

const cv::Mat& MotionExtractor::backgroundGrey() {
  if (!background_valid_ || frames_ - background_frame_ >= std::max(1, options_.background_refresh)) {
    background_frame_ = frames_;
    mog_->getBackgroundImage(background_);
    if (background_.channels() == 3)
      cv::cvtColor(background_, background_grey_, cv::COLOR_BGR2GRAY);  // channel order irrelevant for edges
    else
      background_grey_ = background_;
    background_valid_ = true;
  }
  return background_grey_;
}

}  // namespace gesture_learning::vision
