// Limbs from moving regions (thesis §2.8.1): the foreground regions that originate from the torso, one per side;
// per limb the convex hull gives the hand (the hull point farthest from the shoulder), the deepest convexity
// defect between shoulder and hand gives the elbow (the "break point"), and shallow defects near the hand give
// finer details (fingers). A background-subtraction "ghost" (where a limb was when the model learnt it) is told
// apart from the real limb by edges: the real limb has edges in the current frame, the ghost in the background.
#pragma once

#include "gesture_learning/vision/options.h"
#include "gesture_learning/vision/subject_detector.h"

#include <opencv2/core.hpp>

#include <array>
#include <vector>

namespace gesture_learning::vision {

struct Limb {
  bool found = false;
  cv::Point2d shoulder, elbow, hand;  // pixels of the working image
  double hand_confidence = 0, elbow_confidence = 0;
  bool elbow_from_defect = false;     // false: elbow placed on the shoulder-hand line
  std::vector<cv::Point2d> details;   // fingertip-like points near the hand
  std::vector<cv::Point> contour, hull;
  double length = 0;                  // shoulder to hand, pixels
};

// [0] = the subject's own left limb, [1] = its right (a subject facing the camera has its left on the image right).
using Limbs = std::array<Limb, 2>;

class LimbExtractor {
 public:
  LimbExtractor(LimbOptions options, bool subject_faces_camera);
  // foreground: cleaned motion mask; grey: current frame; background_grey: the model's background (nullptr: no
  // ghost test).
  Limbs extract(const cv::Mat& foreground, const SubjectDetection& subject, const cv::Mat& grey,
                const cv::Mat* background_grey) const;
  // Shoulder positions for a subject (the torso box's top corners, a little lower).
  std::array<cv::Point2d, 2> shoulders(const SubjectDetection& subject) const;

 private:
  LimbOptions options_;
  bool faces_camera_;
};

}  // namespace gesture_learning::vision
