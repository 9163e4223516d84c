// Moving parts (thesis §2.8.1): background subtraction with OpenCV's MOG2, then an opening (erosion + dilation)
// that removes speckle and a closing that fills small holes, both sized relative to the image. Before the
// subtraction each frame is registered to the background's view, so camera jitter does not flicker along edges.
#pragma once

#include "gesture_learning/vision/options.h"

#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>

namespace gesture_learning::vision {

class MotionExtractor {
 public:
  explicit MotionExtractor(MotionOptions options);
  // Updates the background model with `image` (8-bit, 1 or 3 channels) taken at `stamp` seconds and returns the
  // cleaned foreground mask (CV_8UC1, 0 or 255). During warm-up the model learns fast (mean of the frames so far);
  // afterwards at 1/history per frame, so a pose held for about 0.1*history frames fades into the background.
  // `frozen`: the background model does not learn from this frame and is not restarted (the observer itself moves).
  // `subject`: where the observed body is (pixels; empty = unknown), left out of the registration to the view.
  const cv::Mat& apply(const cv::Mat& image, double stamp, bool frozen = false, const cv::Rect& subject = {});
  const cv::Mat& foreground() const { return foreground_; }
  bool warmingUp() const { return warming_up_; }
  // How often the background started over because the camera itself moved (ego-motion).
  long cameraMotions() const { return camera_motions_; }
  // The shift (pixels, frame relative to the background's view) removed from the last frame; 0 when off.
  cv::Point2d lastShift() const { return shift_; }
  // Grey background image of the model (refreshed on first use after background_refresh frames: the model
  // changes at 1/history per frame, and reading it out costs as much as a model update).
  const cv::Mat& backgroundGrey();
  // Clears the pixels of `mask` (CV_8UC1, the size of `region`, a part of the last foreground) where `image` (the
  // frame MOG2 modelled last) lies, in every channel, within the range of the background up to options.jitter_shift
  // away (plus the tolerance), i.e. what the background displaced by up to that much can explain: a camera that shakes
  // by a pixel flickers along every edge of the view, which at 1.5 m (a 28-px head) outweighs a moving hand in the
  // motion energy. Displacement-tolerant subtraction as in Elgammal, Harwood and Davis (ECCV 2000), reduced to its
  // cheapest form; MOG2 has no such option. Off while warming up (no background yet) and while stabilising (the
  // frame is then registered to the background already; its pixels are not in the background's coordinates).
  void dropJitter(const cv::Mat& image, const cv::Rect& region, cv::Mat& mask);
  void reset();

 private:
  MotionOptions options_;
  cv::Ptr<cv::BackgroundSubtractorMOG2> mog_;
  // Registers `input` to reference_ (the background's view); returns the frame MOG2 should see.
  const cv::Mat& stabilise(const cv::Mat& input, double rate);
  void follow(const cv::Point2d& reduced_shift, double rate);  // the view learns this frame
  void refreshBackground();  // background_ (and its grey version) read out again when stale
  cv::Mat jitter_low_, jitter_high_, jitter_mask_;  // dropJitter: the background's range around each pixel
  int jitter_shift_px_ = 0;
  cv::Mat grey_, raw_, foreground_, open_kernel_, close_kernel_, background_, background_grey_;
  cv::Mat small_, reference_, aligned_, aligned_small_, still_, moved_small_;
  cv::Point2d mean_shift_{0, 0};
  cv::Rect subject_;  // running mean of the measured shifts (reduced pixels)
  cv::Point2d shift_{0, 0};
  bool background_valid_ = false, warming_up_ = true;
  double start_stamp_ = 0;
  long frames_ = 0, background_frame_ = -1000000;
  long camera_motions_ = 0;
};

}  // namespace gesture_learning::vision
