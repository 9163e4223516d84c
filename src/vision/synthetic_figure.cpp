#include "gesture_learning/vision/synthetic_figure.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace gesture_learning::vision {
namespace {

using P = FigureProportions;

cv::Point2d along(const cv::Point2d& p, double angle, double length) {
  return {p.x + length * std::cos(angle), p.y - length * std::sin(angle)};  // image y points down
}

cv::Point px(const cv::Point2d& p) { return {static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))}; }

void thickLine(cv::Mat& img, const cv::Point2d& a, const cv::Point2d& b, double thickness, const cv::Scalar& c) {
  cv::line(img, px(a), px(b), c, std::max(1, static_cast<int>(std::lround(thickness))), cv::LINE_AA, 4);
}

void disc(cv::Mat& img, const cv::Point2d& centre, double radius, const cv::Scalar& c) {
  cv::circle(img, px(centre), std::max(1, static_cast<int>(std::lround(radius * 16))), c, cv::FILLED, cv::LINE_AA, 4);
}

cv::Scalar ledScalar(LedColour led) {
  switch (led) {
    case LedColour::Red: return {30, 30, 235};
    case LedColour::Green: return {40, 220, 40};
    default: return {70, 70, 70};
  }
}

}  // namespace

SyntheticScene::SyntheticScene(SceneOptions options) : options_(options) {
  cv::RNG rng(options_.background_seed);
  cv::Mat noise(options_.size, CV_32FC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 40.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 6.0);
  background_.create(options_.size, CV_8UC3);
  for (int y = 0; y < background_.rows; ++y)
    for (int x = 0; x < background_.cols; ++x) {
      const cv::Vec3f n = noise.at<cv::Vec3f>(y, x);
      const double base = 95 + 40.0 * y / background_.rows;  // floor lighter than the wall
      background_.at<cv::Vec3b>(y, x) =
          cv::Vec3b(cv::saturate_cast<uchar>(base + 10 + n[0]), cv::saturate_cast<uchar>(base + n[1]),
                    cv::saturate_cast<uchar>(base - 15 + n[2]));
    }
  // A few pieces of furniture: static edges the background model has to learn.
  for (int i = 0; i < 4; ++i) {
    const int w = rng.uniform(options_.size.width / 12, options_.size.width / 5);
    const int h = rng.uniform(options_.size.height / 10, options_.size.height / 3);
    const int x = rng.uniform(0, options_.size.width - w);
    const int y = rng.uniform(0, options_.size.height - h);
    cv::rectangle(background_, cv::Rect(x, y, w, h),
                  cv::Scalar(rng.uniform(40, 110), rng.uniform(40, 110), rng.uniform(40, 110)), cv::FILLED);
  }
}

FigureTruth SyntheticScene::truthOf(const FigurePose& pose) {
  FigureTruth t;
  const double h = pose.head;
  const double tw = P::kTorsoWidth * h, th = P::kTorsoHeight * h;
  t.torso_box = cv::Rect2d(pose.torso_cx - tw / 2, pose.torso_cy - th / 2, tw, th);
  t.head_box = cv::Rect2d(pose.torso_cx - h / 2, t.torso_box.y - P::kNeck * h - h, h, h);
  t.arm_thickness = P::kArmThickness * h;
  for (int i = 0; i < 2; ++i) {
    const double sx = i == 0 ? t.torso_box.x + tw : t.torso_box.x;  // figure's left = image right
    t.shoulder[i] = {sx, t.torso_box.y + P::kShoulderDrop * th};
    const ArmPose& a = pose.arms[i];
    t.elbow[i] = along(t.shoulder[i], a.shoulder_angle, P::kUpperArm * h);
    const double fore = a.shoulder_angle + a.elbow_bend;
    t.hand[i] = along(t.elbow[i], fore, P::kForearm * h);
    if (a.fingers)
      for (int f = -1; f <= 1; ++f)
        t.finger_tips[i].push_back(along(along(t.hand[i], fore, P::kHandRadius * h * 0.6), fore + 0.75 * f,
                                         P::kFinger * h));
  }
  return t;
}

cv::Mat SyntheticScene::render(const FigurePose& pose, std::uint32_t frame_seed, FigureTruth* truth) const {
  cv::Mat img = background_.clone();
  const FigureTruth t = truthOf(pose);
  const double h = pose.head;
  const cv::Scalar body(215, 215, 215), head(235, 235, 232), dark(60, 60, 60);
  // Legs (static), torso, head.
  for (int s = -1; s <= 1; s += 2) {
    const cv::Point2d hip(pose.torso_cx + s * 0.45 * h, t.torso_box.y + t.torso_box.height);
    thickLine(img, hip, {hip.x + s * 0.1 * h, hip.y + 1.6 * h}, 0.45 * h, body);
  }
  cv::rectangle(img, px(t.torso_box.tl()), px(t.torso_box.br()), body, cv::FILLED, cv::LINE_AA, 4);
  disc(img, {pose.torso_cx, t.torso_box.y + 0.45 * t.torso_box.height}, 0.14 * h, ledScalar(pose.led));  // chest
  thickLine(img, {pose.torso_cx, t.head_box.y + h}, {pose.torso_cx, t.torso_box.y}, 0.3 * h, body);  // neck
  cv::rectangle(img, px(t.head_box.tl()), px(t.head_box.br()), head, cv::FILLED, cv::LINE_AA, 4);
  for (int s = -1; s <= 1; s += 2)  // eyes carry the LEDs, as on a NAO
    disc(img, {pose.torso_cx + s * 0.24 * h, t.head_box.y + 0.42 * h}, 0.13 * h, ledScalar(pose.led));
  thickLine(img, {pose.torso_cx - 0.18 * h, t.head_box.y + 0.75 * h}, {pose.torso_cx + 0.18 * h, t.head_box.y + 0.75 * h},
            0.06 * h, dark);
  // Arms over the torso.
  for (int i = 0; i < 2; ++i) {
    const cv::Scalar arm = i == 0 ? cv::Scalar(200, 205, 210) : cv::Scalar(205, 200, 210);
    thickLine(img, t.shoulder[i], t.elbow[i], t.arm_thickness, arm);
    thickLine(img, t.elbow[i], t.hand[i], t.arm_thickness, arm);
    disc(img, t.elbow[i], t.arm_thickness / 2, arm);
    disc(img, t.hand[i], P::kHandRadius * h, arm);
    for (const auto& tip : t.finger_tips[i]) {
      const double fore = pose.arms[i].shoulder_angle + pose.arms[i].elbow_bend;
      thickLine(img, along(t.hand[i], fore, P::kHandRadius * h * 0.6), tip, P::kFingerThickness * h, arm);
    }
  }
  if (options_.noise_sigma > 0) {
    cv::Mat noise(img.size(), CV_16SC3);
    cv::RNG rng(frame_seed * 2654435761u + 17);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options_.noise_sigma);
    cv::Mat sum;
    img.convertTo(sum, CV_16SC3);
    sum += noise;
    sum.convertTo(img, CV_8UC3);
  }
  if (truth) *truth = t;
  return img;
}

FigurePose restPose(double torso_cx, double torso_cy, double head) {
  FigurePose p;
  p.torso_cx = torso_cx;
  p.torso_cy = torso_cy;
  p.head = head;
  p.arms[0].shoulder_angle = -M_PI / 2 + 0.12;  // figure's left, image right: down and a little out
  p.arms[1].shoulder_angle = -M_PI / 2 - 0.12;
  return p;
}

FigurePose gesturePose(const FigurePose& rest, int kind, double t) {
  FigurePose p = rest;
  t = std::clamp(t, 0.0, 1.0);
  const double s = 0.5 - 0.5 * std::cos(2 * M_PI * t);  // 0 -> 1 -> 0
  auto blend = [s](double a, double b) { return a + (b - a) * s; };
  switch (kind) {
    case 0:  // hit: the figure's left hand goes up (image right), elbow bent
      p.arms[0].shoulder_angle = blend(rest.arms[0].shoulder_angle, 1.1);
      p.arms[0].elbow_bend = blend(rest.arms[0].elbow_bend, 0.7);
      break;
    case 1:  // hug: both arms spread sideways, forearms bent up
      p.arms[0].shoulder_angle = blend(rest.arms[0].shoulder_angle, 0.15);
      p.arms[0].elbow_bend = blend(rest.arms[0].elbow_bend, 0.9);
      p.arms[1].shoulder_angle = blend(rest.arms[1].shoulder_angle, M_PI - 0.15);
      p.arms[1].elbow_bend = blend(rest.arms[1].elbow_bend, -0.9);
      break;
    default:  // wave: right arm up, forearm swinging
      p.arms[1].shoulder_angle = blend(rest.arms[1].shoulder_angle, M_PI - 0.5);
      p.arms[1].elbow_bend = s * (-0.9 + 0.5 * std::sin(6 * M_PI * t));
      break;
  }
  return p;
}

}  // namespace gesture_learning::vision
