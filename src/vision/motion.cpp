#include "gesture_learning/vision/motion.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>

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
  reference_.release();  // the new background's view is the next frame's
  shift_ = mean_shift_ = {0, 0};
}

void MotionExtractor::follow(const cv::Point2d& reduced_shift, double rate) {
  // The view learns this frame at the background's rate, registered to the *mean* camera position: shifted by its
  // measured shift minus the running mean of the measured shifts. Registered to the view itself instead, a
  // registration error of a few hundredths of a pixel, always the same way, would move the view a pixel or more
  // over minutes (the background model moving with it, until the shift passes stabilise_max_shift and the model
  // restarts: on a 13-minute recording gestures were then missed). The mean of the measured shifts carries that
  // same error, so it cancels, and the view stays where the camera is on average. The raw frames' mean would not
  // drift either, but it is blurred by the jitter, and registration on it is worse (91 % instead of 97 % of
  // segmentations within 0.3 s on the perception benchmark).
  if (rate <= 0) return;
  mean_shift_ = (1.0 - rate) * mean_shift_ + rate * reduced_shift;
  const cv::Point2d d = reduced_shift - mean_shift_;
  cv::warpAffine(small_, aligned_small_, cv::Matx23d(1, 0, -d.x, 0, 1, -d.y), small_.size(), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  cv::accumulateWeighted(aligned_small_, reference_, rate);
}

const cv::Mat& MotionExtractor::stabilise(const cv::Mat& input, double rate) {
  // A translation found by OpenCV's ECC (findTransformECC, sub-pixel) between the background's view and this
  // frame, both reduced to stabilise_scale: jitter of a pixel or two needs sub-pixel accuracy (MOG2 sees a third
  // of a pixel along a hard edge), and at a quarter size it costs well under a millisecond. The parts that moved in
  // the last frame are masked out, so a large limb close to the camera does not drag the estimate along.
  // cv::phaseCorrelate is cheaper but biased by up to 0.3 px for shifts under a pixel, and videostab is not in
  // Debian's OpenCV build.
  // grey_ is written only by cvtColor; a grey input is used in place, never stored as grey_ (a later cvtColor
  // into grey_ would then write into the caller's image).
  cv::Mat grey = input;
  if (input.channels() == 3) {
    cv::cvtColor(input, grey_, cv::COLOR_BGR2GRAY);  // channel order irrelevant for a shift
    grey = grey_;
  }
  const cv::Size reduced(std::max(16, static_cast<int>(grey.cols * options_.stabilise_scale)),
                         std::max(16, static_cast<int>(grey.rows * options_.stabilise_scale)));
  const double up = static_cast<double>(grey.cols) / reduced.width;
  cv::resize(grey, small_, reduced, 0, 0, cv::INTER_AREA);
  small_.convertTo(small_, CV_32F);
  if (reference_.empty() || reference_.size() != small_.size()) {
    reference_ = small_.clone();
    shift_ = mean_shift_ = {0, 0};
    return input;
  }
  still_.create(reduced, CV_8UC1);
  still_.setTo(255);
  if (!foreground_.empty() && foreground_.size() == input.size()) {
    cv::resize(foreground_, moved_small_, reduced, 0, 0, cv::INTER_AREA);
    cv::dilate(moved_small_, moved_small_, cv::Mat(), cv::Point(-1, -1), 2);
    still_.setTo(0, moved_small_);
  }
  if (subject_.area() > 0) {  // the subject's body sways and breathes with its arms: not the room
    const double f = 1.0 / up;
    still_(cv::Rect(static_cast<int>(subject_.x * f), static_cast<int>(subject_.y * f),
                    static_cast<int>(std::ceil(subject_.width * f)), static_cast<int>(std::ceil(subject_.height * f))) &
           cv::Rect(0, 0, still_.cols, still_.rows)).setTo(0);
  }
  cv::Mat warp = cv::Mat::eye(2, 3, CV_32F);  // jitter is independent from frame to frame: start from none
  shift_ = {0, 0};
  if (cv::countNonZero(still_) < 0.25 * static_cast<double>(still_.total())) return input;  // too little room
  try {
    cv::findTransformECC(reference_, small_, warp, cv::MOTION_TRANSLATION,
                         cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 10, 1e-3), still_, 3);
  } catch (const cv::Exception&) {
    return input;  // ECC did not converge (a featureless view): leave the frame as it is
  }
  const cv::Point2d reduced_shift(warp.at<float>(0, 2), warp.at<float>(1, 2));
  if (std::hypot(reduced_shift.x, reduced_shift.y) * up > options_.stabilise_max_shift * input.cols)
    return input;  // not jitter: the camera moved (the ego-motion restart handles that)
  shift_ = up * reduced_shift;
  const cv::Matx23d to_reference(1, 0, -shift_.x, 0, 1, -shift_.y);
  cv::warpAffine(input, aligned_, to_reference, input.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  follow(reduced_shift, rate);
  return aligned_;
}

const cv::Mat& MotionExtractor::apply(const cv::Mat& image, double stamp, bool frozen, const cv::Rect& subject) {
  subject_ = subject;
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
  // What MOG2 models: the frame itself, or its grey version when options_.colour is off (channel order irrelevant).
  auto model_input = [&](const cv::Mat& frame) -> const cv::Mat& {
    if (options_.colour || frame.channels() != 3) return frame;
    cv::cvtColor(frame, grey_, cv::COLOR_BGR2GRAY);
    return grey_;
  };
  const bool stabilising = options_.stabilise_max_shift > 0;
  mog_->apply(model_input(stabilising ? stabilise(image, rate) : image), raw_, rate);
  ++frames_;
  // Ego-motion: when most of the image changed at once, the camera moved, not the subject. The old background
  // no longer lies under the pixels; start over from this frame (a new warm-up, during which nothing counts as
  // motion), instead of reporting the whole room as a moving limb for the next history frames.
  if (!warming_up_ && !frozen && cv::countNonZero(raw_) > options_.camera_motion_fraction * static_cast<double>(raw_.total())) {
    reset();
    start_stamp_ = stamp;
    if (stabilising) stabilise(image, 0.0);  // the new background's view: this frame, as it is (not shifted)
    mog_->apply(model_input(image), raw_, 1.0);
    frames_ = 1;
    warming_up_ = true;
    ++camera_motions_;
  }
  if (warming_up_) background_valid_ = false;  // the model changes fast while warming up
  cv::morphologyEx(raw_, foreground_, cv::MORPH_OPEN, open_kernel_);
  if (!close_kernel_.empty()) cv::morphologyEx(foreground_, foreground_, cv::MORPH_CLOSE, close_kernel_);
  if (warming_up_) foreground_.setTo(0);  // the model is not ready: nothing counts as motion yet
  if (shift_.x != 0 || shift_.y != 0)  // back into the frame the subject detector and the limbs see
    cv::warpAffine(foreground_, foreground_, cv::Matx23d(1, 0, shift_.x, 0, 1, shift_.y), foreground_.size(),
                   cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  return foreground_;
}

void MotionExtractor::refreshBackground() {
  if (background_valid_ && frames_ - background_frame_ < std::max(1, options_.background_refresh)) return;
  background_frame_ = frames_;
  mog_->getBackgroundImage(background_);
  if (background_.channels() == 3)
    cv::cvtColor(background_, background_grey_, cv::COLOR_BGR2GRAY);  // channel order irrelevant for edges
  else
    background_grey_ = background_;
  background_valid_ = true;
}

const cv::Mat& MotionExtractor::backgroundGrey() {
  refreshBackground();
  return background_grey_;
}

void MotionExtractor::dropJitter(const cv::Mat& image, const cv::Rect& region, cv::Mat& mask) {
  const int shift = options_.jitter_shift > 0
                        ? std::max(1, static_cast<int>(std::lround(options_.jitter_shift * image.cols)))
                        : 0;
  if (shift == 0 || warming_up_ || options_.stabilise_max_shift > 0 || cv::countNonZero(mask) == 0) return;
  const long refreshed = background_frame_;
  refreshBackground();
  if (background_.size() != image.size() || background_.type() != image.type()) return;
  if (refreshed != background_frame_ || jitter_low_.size() != background_.size() || jitter_shift_px_ != shift) {
    // Per pixel, the range of the background within `shift` px, widened by the tolerance: computed once per
    // background read-out, so a frame costs two comparisons.
    const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * shift + 1, 2 * shift + 1));
    const cv::Scalar tolerance = cv::Scalar::all(options_.jitter_tolerance);
    cv::erode(background_, jitter_low_, square, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    cv::subtract(jitter_low_, tolerance, jitter_low_);
    cv::dilate(background_, jitter_high_, square, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    cv::add(jitter_high_, tolerance, jitter_high_);
    jitter_shift_px_ = shift;
  }
  // Jitter: every channel lies inside the range (a sub-pixel shift blends neighbouring background values).
  cv::inRange(image(region), jitter_low_(region), jitter_high_(region), jitter_mask_);
  mask.setTo(0, jitter_mask_);
}

}  // namespace gesture_learning::vision
