// Synthetic test images: a drawn robot-like stick figure with known head/torso boxes, limbs, hand positions and
// angles, on a static textured background. Used by the gtests of every stage, by the bench on the same frames,
// and to train a detector when no simulator renders exist. Deterministic for a given seed.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace gesture_learning::vision {

enum class LedColour : std::uint8_t { Off = 0, Red = 1, Green = 2 };

// Pose of one arm. Angles in radians in the image's subject frame: 0 = observer's right, pi/2 = up.
struct ArmPose {
  double shoulder_angle = -1.45;  // direction of the upper arm (rest: hanging down, slightly out)
  double elbow_bend = 0.0;        // forearm direction = shoulder_angle + elbow_bend
  bool fingers = false;           // draw three fingers at the hand (details)
};

struct FigurePose {
  double torso_cx = 160;   // torso centre x, pixels
  double torso_cy = 140;   // torso centre y, pixels
  double head = 30;        // head height, pixels (all other sizes follow from it)
  // arms[0] is the figure's own left arm, which appears on the image's right (the figure faces the camera)
  std::array<ArmPose, 2> arms{};
  LedColour led = LedColour::Off;
};

// Ground truth of one rendered figure, pixels.
struct FigureTruth {
  cv::Rect2d head_box, torso_box;
  std::array<cv::Point2d, 2> shoulder, elbow, hand;  // [0] = figure's left
  std::array<std::vector<cv::Point2d>, 2> finger_tips;
  double arm_thickness = 0;
};

struct SceneOptions {
  cv::Size size{320, 240};
  std::uint32_t background_seed = 1;  // texture of the static background
  double noise_sigma = 2.0;           // per-frame sensor noise, grey levels
};

// Proportions in head heights (public so tests can derive expectations).
struct FigureProportions {
  static constexpr double kTorsoWidth = 1.6, kTorsoHeight = 2.0, kNeck = 0.15;
  static constexpr double kUpperArm = 1.1, kForearm = 1.0, kArmThickness = 0.32, kHandRadius = 0.22;
  static constexpr double kFinger = 0.45, kFingerThickness = 0.09, kShoulderDrop = 0.1;  // drop: of torso height
};

class SyntheticScene {
 public:
  explicit SyntheticScene(SceneOptions options = {});
  // Renders one BGR frame; `frame_seed` drives the sensor noise.
  cv::Mat render(const FigurePose& pose, std::uint32_t frame_seed, FigureTruth* truth = nullptr) const;
  const cv::Mat& background() const { return background_; }
  static FigureTruth truthOf(const FigurePose& pose);

 private:
  SceneOptions options_;
  cv::Mat background_;
};

// A figure standing still with both arms hanging slightly outwards.
FigurePose restPose(double torso_cx, double torso_cy, double head);

// Arm angle keyframes for a simple gesture; t in [0, 1] over the gesture. `kind` 0 = raise one hand ("hit"),
// 1 = spread both arms ("hug"), 2 = wave.
FigurePose gesturePose(const FigurePose& rest, int kind, double t);

}  // namespace gesture_learning::vision
