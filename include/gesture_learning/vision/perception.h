// The whole perception stage for one camera: subject detection -> background subtraction -> limbs -> feature
// graph -> gesture segmentation, plus the feedback light and the debug image. ROS-free: the Perception nodelet
// and the perception_video tool both call Perception::process(), so live, bag and video input share one code path.
#pragma once

#include "gesture_learning/common/feature_graph.h"
#include "gesture_learning/vision/feedback_light.h"
#include "gesture_learning/vision/limbs.h"
#include "gesture_learning/vision/motion.h"
#include "gesture_learning/vision/options.h"
#include "gesture_learning/vision/segmenter.h"
#include "gesture_learning/vision/subject_detector.h"

#include <opencv2/core.hpp>

#include <array>
#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace gesture_learning::vision {

// Builds the feature graph of a frame (thesis §2.8.2) in the subject frame: origin at the torso centre at the
// gesture's start, x to the observer's right, y up, unit = the head height measured at the gesture's start (so a
// whole gesture shares one frame and one scale). Keeps left/right hand identity stable across frames.
class FeatureGraphBuilder {
 public:
  // Fixes the subject frame (call at a gesture's start).
  void setReference(const SubjectDetection& subject);
  void clearReference() { has_reference_ = false; }
  bool hasReference() const { return has_reference_; }
  common::FeatureGraph build(const SubjectDetection& subject, Limbs& limbs, double stamp, std::uint32_t seq,
                             double motion_energy);

 private:
  bool has_reference_ = false;
  cv::Point2d origin_;
  double unit_ = 1;
  std::array<cv::Point2d, 2> last_hands_{};
  std::array<bool, 2> last_found_{false, false};
};

struct StageTimes {  // milliseconds
  double convert = 0, detect = 0, motion = 0, limbs = 0, graph = 0, light = 0, total = 0;
};

struct PerceptionResult {
  bool ok = false;
  std::string error;            // why the frame was rejected (ok == false)
  cv::Mat image;                // the working image (input resized to working_width), channel order as input
  bool rgb = false;
  double scale = 1;             // working pixels per input pixel
  SubjectDetection subject;
  Limbs limbs;
  double motion_energy = 0;
  bool in_gesture = false;
  std::vector<SegmentEvent> segments;
  common::FeatureGraph graph;
  FeedbackLightReading light;
  StageTimes times;
};

class Perception {
 public:
  // detector may be null: then it is built from options.detector (throws std::runtime_error on a bad file).
  explicit Perception(PerceptionOptions options, std::unique_ptr<SubjectDetector> detector = nullptr);
  // image: 8-bit, 1, 3 or 4 channels (`rgb` gives the channel order of colour images); stamp in seconds.
  // Never throws on bad frames: returns ok = false with the reason.
  PerceptionResult process(const cv::Mat& image, bool rgb, double stamp, std::uint32_t seq);
  // A PrimitiveEvent: oracle segmentation input (ground truth, ablation only) and, for options.motion.own_robot,
  // the observer's own motion (it freezes the background model while the observer moves).
  void addPrimitiveEvent(const std::string& robot, const std::string& primitive, bool started, double stamp);
  // Whether the observer itself was executing a primitive at `stamp` (its own events only).
  bool ownMotionAt(double stamp) const;
  void reset();
  const PerceptionOptions& options() const { return options_; }
  // Between two frames: `options` in force from the next frame on. Only live settings (perceptionSettings'
  // markLive) may differ from options(); the stages keep their state (the tracked subject, a gesture under way).
  // Throws common::SettingError naming the key when another setting differs or a rule between keys is broken;
  // nothing changes then.
  void retune(const PerceptionOptions& options);

 private:
  PerceptionOptions options_;
  std::unique_ptr<SubjectDetector> detector_;
  MotionExtractor motion_;
  LimbExtractor limbs_;
  FeatureGraphBuilder graph_;
  MotionSegmenter motion_segmenter_;
  OracleSegmenter oracle_segmenter_;
  FeedbackLightDetector light_;
  bool oracle_ = false, was_moving_ = false;
  std::deque<std::pair<double, double>> own_motion_;  // [start, end] of the observer's own primitives, end = inf while open
  cv::Mat grey_buffer_, energy_mask_;     // owned: never a view of an input image
  cv::Size stream_size_;                  // of the stream's first frame (empty until then, and after reset())
  int stream_channels_ = 0;
};

// The subject region whose moving fraction is the motion energy (whole image when nobody is found).
cv::Rect motionRegion(const SubjectDetection& subject, const cv::Size& size);

// Debug view like the thesis' skeleton view: head/torso boxes, limb contours and hulls, the graph's skeleton,
// elbows, hands and details, motion energy, segment state and the feedback light. Returns a BGR image.
cv::Mat drawDebug(const PerceptionResult& result);

}  // namespace gesture_learning::vision
