// Ego-motion: when the observing robot moves, its camera view shifts as a whole; the motion stage must start its
// background over instead of reporting the whole room as moving, and must still see a limb that moves.
#include "gesture_learning/vision/motion.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

using gesture_learning::vision::MotionExtractor;
using gesture_learning::vision::MotionOptions;

namespace {

// A textured "room" (so a shift changes most pixels), seen through a 320x240 window at horizontal offset dx.
cv::Mat view(int dx, int arm_y = -1) {
  static cv::Mat room = [] {
    cv::Mat r(240, 480, CV_8UC3);
    cv::RNG rng(3);
    for (int x = 0; x < r.cols; x += 12)
      for (int y = 0; y < r.rows; y += 12)
        cv::rectangle(r, cv::Rect(x, y, 12, 12), cv::Scalar(rng.uniform(30, 220), rng.uniform(30, 220), rng.uniform(30, 220)),
                      cv::FILLED);
    return r;
  }();
  cv::Mat v = room(cv::Rect(dx, 0, 320, 240)).clone();
  if (arm_y >= 0) cv::rectangle(v, cv::Rect(150, arm_y, 60, 14), cv::Scalar(250, 250, 250), cv::FILLED);
  return v;
}

// The same view shaken by a sub-pixel camera jitter (dx, dy) in pixels, as the simulator's randomised camera does.
cv::Mat jittered(double dx, double dy, int arm_y = -1) {
  cv::Mat out;
  cv::warpAffine(view(40, arm_y), out, cv::Matx23d(1, 0, dx, 0, 1, dy), cv::Size(320, 240), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  return out;
}

// Stabilisation is experimental and off by default (config/perception.yaml); these tests switch it on.
MotionOptions stabilised() {
  MotionOptions o;
  o.stabilise_max_shift = 0.03;
  return o;
}

double foregroundFraction(const cv::Mat& mask) { return cv::countNonZero(mask) / static_cast<double>(mask.total()); }

TEST(EgoMotion, ACameraShiftRestartsTheBackgroundInsteadOfLastingForeground) {
  MotionOptions options;
  MotionExtractor motion(options);
  double t = 0;
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) motion.apply(view(0), t);  // 2 s still: warmed up
  ASSERT_FALSE(motion.warmingUp());
  EXPECT_LT(foregroundFraction(motion.foreground()), 0.01);
  EXPECT_EQ(motion.cameraMotions(), 0);

  for (int dx = 4; dx <= 80; dx += 4, t += 1.0 / 30) motion.apply(view(dx), t);  // the robot steps aside
  EXPECT_GE(motion.cameraMotions(), 1);
  for (int i = 0; i < 45; ++i, t += 1.0 / 30) motion.apply(view(80), t);  // and stands still again
  EXPECT_FALSE(motion.warmingUp());
  EXPECT_LT(foregroundFraction(motion.foreground()), 0.01) << "the old background still shows through";
}

TEST(EgoMotion, AMovingLimbIsNotTakenForCameraMotion) {
  MotionOptions options;
  MotionExtractor motion(options);
  double t = 0;
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) motion.apply(view(0), t);
  double seen = 0;
  for (int y = 200; y >= 60; y -= 5, t += 1.0 / 30) seen = std::max(seen, foregroundFraction(motion.apply(view(0, y), t)));
  EXPECT_EQ(motion.cameraMotions(), 0);
  EXPECT_GT(seen, 0.005) << "the arm must show as foreground";
}

TEST(EgoMotion, WithoutTheRestartTheOldBackgroundLingers) {  // the control: what the restart prevents
  MotionOptions options;
  options.camera_motion_fraction = 1.0;  // never restart
  MotionExtractor motion(options);
  double t = 0;
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) motion.apply(view(0), t);
  for (int dx = 4; dx <= 80; dx += 4, t += 1.0 / 30) motion.apply(view(dx), t);
  for (int i = 0; i < 45; ++i, t += 1.0 / 30) motion.apply(view(80), t);
  EXPECT_GT(foregroundFraction(motion.foreground()), 0.2);
}

// A camera that shakes by about a pixel per frame (std 1.2 px), from the first frame on: warm up for 2 s, then
// 40 more frames; returns the largest foreground fraction of those, and the largest error of the measured shift.
std::pair<double, double> shake(MotionExtractor& motion, int arm_from_y = -1) {
  double t = 0;
  cv::RNG rng(7);
  // The background's view is the mean of the warm-up frames (1 s): shifts are measured from their mean jitter.
  double mx = 0, my = 0;
  int warmup_frames = 0;
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) {
    const double dx = rng.gaussian(1.2), dy = rng.gaussian(1.2);
    if (t < MotionOptions{}.warmup_s) mx += dx, my += dy, ++warmup_frames;
    motion.apply(jittered(dx, dy), t);
  }
  mx /= warmup_frames;
  my /= warmup_frames;
  double worst = 0, shift_error = 0;
  for (int i = 0; i < 40; ++i, t += 1.0 / 30) {
    const double dx = rng.gaussian(1.2), dy = rng.gaussian(1.2);
    const int arm = arm_from_y < 0 ? -1 : arm_from_y - 3 * i;
    worst = std::max(worst, foregroundFraction(motion.apply(jittered(dx, dy, arm), t)));
    if (std::hypot(dx - mx, dy - my) < 0.03 * 320)  // beyond stabilise_max_shift nothing is corrected
      shift_error = std::max(shift_error, std::hypot(motion.lastShift().x - (dx - mx), motion.lastShift().y - (dy - my)));
  }
  return {worst, shift_error};
}

TEST(CameraJitter, IsRegisteredAwayBeforeTheBackgroundSubtraction) {
  MotionExtractor motion(stabilised());
  const auto [worst, shift_error] = shake(motion);
  EXPECT_LT(worst, 0.002) << "jitter flickers along the edges";
  EXPECT_LT(shift_error, 0.4) << "the measured shift (px) is not the camera's";
  EXPECT_EQ(motion.cameraMotions(), 0);
}

TEST(CameraJitter, WithoutStabilisationFlickersAlongEveryEdge) {  // the control: what the registration removes
  MotionExtractor motion(MotionOptions{});  // the default: off
  EXPECT_GT(shake(motion).first, 0.01);
  EXPECT_EQ(motion.lastShift(), cv::Point2d(0, 0));
}

TEST(CameraJitter, AMovingLimbStillShowsThroughTheJitter) {
  MotionExtractor motion(stabilised());
  EXPECT_GT(shake(motion, 200).first, 0.005) << "the arm must show as foreground";
}

// The background's view follows the frames as they came, at the background's rate: a camera that settled 1.5 px
// away is, after a while, the new view (shift about 0): still, nothing moves, and nothing restarted. A view fed
// with registered frames instead would never move, and would carry any registration bias along for ever.
TEST(CameraJitter, TheViewFollowsTheCameraNotItsOwnRegistrations) {
  MotionExtractor motion(stabilised());
  double t = 0;
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) motion.apply(jittered(0, 0), t);
  motion.apply(jittered(1.5, 0), t);
  EXPECT_NEAR(motion.lastShift().x, 1.5, 0.35);
  double worst = 0;
  for (int i = 0; i < 1500; ++i, t += 1.0 / 30) {
    const double fraction = foregroundFraction(motion.apply(jittered(1.5, 0), t));
    if (i >= 1400) worst = std::max(worst, fraction);  // while the view moves, MOG2 catches up in its own way
  }
  EXPECT_LT(std::abs(motion.lastShift().x), 0.3) << "the view did not follow the camera";
  EXPECT_LT(worst, 0.002);
  EXPECT_EQ(motion.cameraMotions(), 0);
}

// The same view seen by a point-sampling camera (the simulator's ray caster) shaken by a whole pixel or none.
cv::Mat pointSampled(int dx, int dy, int arm_y = -1) {
  cv::Mat out;
  cv::warpAffine(view(40, arm_y), out, cv::Matx23d(1, 0, dx, 0, 1, dy), cv::Size(320, 240), cv::INTER_NEAREST,
                 cv::BORDER_REPLICATE);
  return out;
}

// The displacement-tolerant test of the motion energy (MotionExtractor::dropJitter, on by default): a camera that
// starts to shake by up to a pixel flickers along every edge of the foreground; what the background up to a pixel
// away explains is dropped, and a limb that moves is kept. Returns the largest foreground fraction over 40 shaken
// frames after a warm-up, before and after the test.
std::pair<double, double> shakeByAPixel(MotionExtractor& motion, int arm_from_y = -1) {
  double t = 0;
  cv::RNG rng(11);
  // Still while the background warms up, then shaken: MOG2 has no mode yet for the view a pixel away.
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) motion.apply(pointSampled(0, 0), t);
  double before = 0, after = 0;
  const cv::Rect whole(0, 0, 320, 240);
  for (int i = 0; i < 40; ++i, t += 1.0 / 30) {
    const cv::Mat frame = pointSampled(rng.uniform(-1, 2), rng.uniform(-1, 2), arm_from_y < 0 ? -1 : arm_from_y - 3 * i);
    cv::Mat mask = motion.apply(frame, t).clone();
    before = std::max(before, foregroundFraction(mask));
    motion.dropJitter(frame, whole, mask);
    after = std::max(after, foregroundFraction(mask));
  }
  return {before, after};
}

TEST(CameraJitter, WhatMatchesTheBackgroundAPixelAwayIsNotMotion) {
  MotionExtractor motion(MotionOptions{});
  const auto [before, after] = shakeByAPixel(motion);
  EXPECT_GT(before, 0.005) << "the control: the shaken view flickers along its edges";
  EXPECT_LT(after, 0.1 * before) << "the flicker is still counted as motion";
}

TEST(CameraJitter, AMovingLimbSurvivesTheDisplacementTest) {
  MotionExtractor motion(MotionOptions{});
  EXPECT_GT(shakeByAPixel(motion, 200).second, 0.008) << "the arm (1.1 % of the view) must stay foreground";
}

TEST(CameraJitter, TheDisplacementTestCanBeSwitchedOff) {
  MotionOptions off;
  off.jitter_shift = 0;
  MotionExtractor motion(off);
  const auto [before, after] = shakeByAPixel(motion);
  EXPECT_EQ(after, before);
}

}  // namespace
