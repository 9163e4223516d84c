// Subject detection (thesis §6.3.1): the observed robot's (or person's) head and torso in each frame.
// Two detectors share one tracking/smoothing front end:
//  - HogSvmSubjectDetector: the project's NAO detector, HOG features + a linear cv::ml::SVM trained from rendered
//    images (OpenCV 4.6 has no opencv_traincascade); the file is a parameter.
//  - CascadeSubjectDetector: OpenCV's stock Haar cascades (frontal face, optional upper body) for people; any
//    cascade file (also the thesis' own NAO cascades) is a parameter.
// Search regions, search sizes, jump limits and smoothing are relative to the image and to the head size.
#pragma once

#include "gesture_learning/vision/options.h"

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gesture_learning::vision {

struct Candidate {
  cv::Rect2d box;
  double score = 0;  // detector-specific; higher is better
};

struct SubjectDetection {
  bool found = false;       // a head (and hence a torso estimate) is known for this frame
  cv::Rect2d head, torso;   // pixels of the working image
  double head_confidence = 0, torso_confidence = 0;  // 0..1
  bool torso_inferred = false;  // torso estimated from the head's size and place, not detected
  int held_frames = 0;          // frames since the detector last confirmed the head (0 = this frame)
  bool full_search = false;     // this frame searched the whole head region (not just around the last head)
  double headSize() const { return head.height; }
};

double iou(const cv::Rect2d& a, const cv::Rect2d& b);

// Tracking front end: the first frame (and every redetect_every frames, and when lost) searches the whole head
// region over all sizes; otherwise only around the last head at sizes near its size. Boxes are smoothed
// exponentially, implausible jumps rejected, and a lost head is held for a few frames.
class SubjectDetector {
 public:
  explicit SubjectDetector(DetectorOptions options);
  virtual ~SubjectDetector() = default;
  SubjectDetection detect(const cv::Mat& grey);
  void reset();
  const DetectorOptions& options() const { return options_; }
  // New options between two frames; the tracked subject is kept (Perception::retune).
  virtual void setOptions(DetectorOptions options) { options_ = std::move(options); }

 protected:
  // Head candidates inside `roi` with heights in [min_h, max_h] pixels, best first.
  virtual std::vector<Candidate> findHeads(const cv::Mat& grey, const cv::Rect& roi, double min_h, double max_h) = 0;
  // Torso for a given head; nullopt = infer it from the head.
  virtual std::optional<Candidate> findTorso(const cv::Mat& grey, const cv::Rect2d& head) { return std::nullopt; }
  // 0..1 from a raw score.
  virtual double confidenceOf(double score) const = 0;
  // Whether findTorso() can detect (not only infer) a torso: then a new subject needs one below its head.
  virtual bool detectsTorso() const { return false; }
  cv::Rect2d inferredTorso(const cv::Rect2d& head) const;
  int countCircles(const cv::Mat& grey, const cv::Rect2d& box) const;

  DetectorOptions options_;

 private:
  std::optional<Candidate> choose(const std::vector<Candidate>& candidates, const cv::Mat& grey, bool acquiring);
  long frame_ = 0, last_full_ = -1000000;
  bool have_ = false;
  SubjectDetection last_;
};

// --- HOG + linear SVM ------------------------------------------------------------------------------------
struct HogSvmModel {
  std::string part;                 // "head" or "torso"
  cv::Size window{24, 24};
  cv::Size cell{6, 6}, block{12, 12}, block_stride{6, 6};
  int bins = 9;
  std::vector<float> detector;      // HOGDescriptor::setSVMDetector layout: weights then bias
  double threshold = 0.0;           // decision value of a hit
  double score_scale = 1.0;         // decision value that maps to confidence ~0.73 (logistic)
  cv::HOGDescriptor descriptor() const;
  bool empty() const { return detector.empty(); }
  // Hits in `roi` of `grey` with heights in [min_h, max_h], best first (non-maximum suppressed).
  std::vector<Candidate> detect(const cv::Mat& grey, const cv::Rect& roi, double min_h, double max_h, double step,
                                double min_score) const;
  double score(const cv::Mat& window_grey) const;  // decision value of one window-sized patch
};

struct HogSvmDetectorFile {
  HogSvmModel head, torso;  // torso may be empty (then it is inferred from the head)
  std::string trained_on;   // free text: where the training images came from
  // Torso geometry relative to the head, measured on the training labels (0 / -1e9: use the options' values).
  double torso_width_ratio = 0, torso_height_ratio = 0, torso_offset_ratio = -1e9;
  void save(const std::string& path) const;
  static HogSvmDetectorFile load(const std::string& path);  // throws std::runtime_error naming file and field

 private:
  static HogSvmDetectorFile readDetectorFile(const cv::FileStorage& fs, const std::string& path);
};

// One training image with its ground-truth boxes (labels only: never used at run time).
struct LabelledImage {
  cv::Mat grey;
  std::vector<cv::Rect2d> heads, torsos;
};

struct TrainOptions {
  int window_height = 24;     // HOG window height, pixels (width follows the median box aspect, multiple of cell)
  int cell = 6;
  double svm_c = 0.05;
  int negatives_per_image = 12;
  int jitter_per_positive = 2;      // extra positives shifted/scaled by a few percent
  int hard_negative_rounds = 1;
  unsigned seed = 1;
};

struct TrainReport {
  int positives = 0, negatives = 0, hard_negatives = 0;
  double train_accuracy = 0;
};

// Trains one part ("head" or "torso") from labelled images.
HogSvmModel trainHogSvm(const std::vector<LabelledImage>& images, const std::string& part, const TrainOptions& options,
                        TrainReport* report = nullptr);

class HogSvmSubjectDetector : public SubjectDetector {
 public:
  HogSvmSubjectDetector(DetectorOptions options, HogSvmDetectorFile models);
  const HogSvmDetectorFile& models() const { return models_; }
  void setOptions(DetectorOptions options) override;

 protected:
  std::vector<Candidate> findHeads(const cv::Mat& grey, const cv::Rect& roi, double min_h, double max_h) override;
  std::optional<Candidate> findTorso(const cv::Mat& grey, const cv::Rect2d& head) override;
  double confidenceOf(double score) const override;
  bool detectsTorso() const override { return !models_.torso.empty(); }

 private:
  void useModelGeometry();  // the torso geometry the detector file was trained with wins over the options'
  HogSvmDetectorFile models_;
};

// --- Haar cascades (people) ----------------------------------------------------------------------------------
class CascadeSubjectDetector : public SubjectDetector {
 public:
  explicit CascadeSubjectDetector(DetectorOptions options);  // throws std::runtime_error naming a bad file

 protected:
  std::vector<Candidate> findHeads(const cv::Mat& grey, const cv::Rect& roi, double min_h, double max_h) override;
  std::optional<Candidate> findTorso(const cv::Mat& grey, const cv::Rect2d& head) override;
  double confidenceOf(double score) const override;

 private:
  cv::CascadeClassifier face_, upper_body_;
};

// Builds the detector the options ask for; throws std::runtime_error naming the file or type at fault.
std::unique_ptr<SubjectDetector> makeSubjectDetector(const DetectorOptions& options);

}  // namespace gesture_learning::vision
