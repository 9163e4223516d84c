// Helpers shared by the vision gtests: a detector that returns the synthetic figure's ground truth (to test the
// later stages on their own) and sequence rendering.
#pragma once

#include "gesture_learning/vision/perception.h"
#include "gesture_learning/vision/synthetic_figure.h"

#include <cmath>
#include <memory>
#include <optional>
#include <vector>

namespace gesture_learning::vision::testing {

// Ground-truth detector for stage tests: the boxes of the pose set before each frame.
class TruthDetector : public SubjectDetector {
 public:
  TruthDetector() : SubjectDetector(DetectorOptions{}) { options_.smoothing = 1.0; }
  void set(const FigureTruth& t) { truth_ = t; }

 protected:
  std::vector<Candidate> findHeads(const cv::Mat&, const cv::Rect&, double, double) override {
    return {{truth_.head_box, 1.0}};
  }
  std::optional<Candidate> findTorso(const cv::Mat&, const cv::Rect2d&) override {
    return Candidate{truth_.torso_box, 1.0};
  }
  double confidenceOf(double) const override { return 1.0; }

 private:
  FigureTruth truth_;
};

// A pipeline on the ground-truth detector, with direct access to the detector.
struct TruthPipeline {
  explicit TruthPipeline(PerceptionOptions o = {}) {
    auto d = std::make_unique<TruthDetector>();
    detector = d.get();
    perception = std::make_unique<Perception>(o, std::move(d));
  }
  PerceptionResult step(const SyntheticScene& scene, const FigurePose& pose, double stamp, std::uint32_t seq,
                        FigureTruth* truth_out = nullptr) {
    FigureTruth t;
    const cv::Mat img = scene.render(pose, seq, &t);
    detector->set(t);
    if (truth_out) *truth_out = t;
    return perception->process(img, false, stamp, seq);
  }
  TruthDetector* detector = nullptr;
  std::unique_ptr<Perception> perception;
};

inline double dist(const cv::Point2d& a, const cv::Point2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Hand tip of the synthetic arm: the far edge of the hand disc along the forearm.
inline cv::Point2d handTip(const FigureTruth& t, int i) {
  const cv::Point2d d = t.hand[i] - t.elbow[i];
  const double n = std::hypot(d.x, d.y);
  return t.hand[i] + d * (FigureProportions::kHandRadius * t.head_box.height / n);
}

}  // namespace gesture_learning::vision::testing
