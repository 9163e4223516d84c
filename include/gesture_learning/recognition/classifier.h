// The classifier seam: classifier.yaml names its `kind` (absent = rprop_mlp, the thesis' network), and
// makeClassifier builds the reader of that kind. A kind takes the input vector, the detector outputs then the pose
// summary (docs/MODEL_FORMATS.md), or (uses_sequence: dtw_kernel) the segment's encoded sequence, and returns class
// probabilities. A new kind is one class derived from ClassifierKind, its reader, and one line in makeClassifier's
// table (src/recognition/classifier.cpp).
#pragma once

#include "gesture_learning/recognition/pose_summary.h"

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace gesture_learning::recognition {

// A model file that cannot be used: the message names the file and the field.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What every kind shares: the names of its outputs and what its input is made of.
class ClassifierKind {
 public:
  virtual ~ClassifierKind() = default;
  std::string source;                  // file it was read from (for messages)
  std::vector<std::string> class_names;
  int inputs = 0;                      // values it reads: detectors (when uses_detectors) + pose_summary.size()
  PoseSummary pose_summary;            // optional field `pose_summary`; absent = time_bins 0
  bool uses_detectors = true;          // false (lda's `inputs_from: pose_summary`): the pose summary alone
  // true (dtw_kernel): the kind classifies the segment's encoded sequence itself (sequenceProbabilities), not x;
  // `inputs` is then the sequence's columns and a dataset without sequences cannot be classified by it.
  bool uses_sequence = false;

  virtual std::string kind() const = 0;
  // x = [detector outputs, pose summary]. A model with uses_detectors false reads the last `inputs` values (the
  // pose summary); otherwise x must have exactly `inputs` values. Throws InputError on a wrong size, a NaN input
  // or outputs that are not finite (and, for a kind with uses_sequence, always: it needs the sequence).
  virtual Eigen::VectorXd probabilities(const Eigen::VectorXd& x) const = 0;
  // For uses_sequence kinds: the probabilities of an encoded sequence (encodeSequence, N x kSequenceColumns
  // CV_32F). The other kinds throw InputError.
  virtual Eigen::VectorXd sequenceProbabilities(const cv::Mat& encoded) const;

 protected:
  // The values of x this model reads (see probabilities), checked for size and finiteness.
  Eigen::VectorXd ownInputs(const Eigen::VectorXd& x) const;
};

// kind: lda — a linear decision function (shrinkage LDA trained by scikit-learn, gesture_learning.classifier):
// p = softmax(coef * (a .* x + b) + intercept).
class LdaClassifier : public ClassifierKind {
 public:
  Eigen::VectorXd input_a, input_b;  // x' = a .* x + b (the training data's standardisation)
  Eigen::MatrixXd coef;              // K x inputs
  Eigen::VectorXd intercept;         // K

  std::string kind() const override { return "lda"; }
  Eigen::VectorXd decision(const Eigen::VectorXd& x) const;  // coef x' + intercept, for x as in probabilities()
  Eigen::VectorXd probabilities(const Eigen::VectorXd& x) const override;
};

// kind: dtw_kernel — a multinomial logistic regression (scikit-learn, gesture_learning.classifier.DtwKernel) over
// DTW-kernel similarities of the segment's sequence to P stored training sequences (the prototypes, read from the
// file `prototypes_file` next to classifier.yaml): the sequence is resampled to `frames` rows (cv::resize
// INTER_AREA), each column scaled (a x + b), then k_p = exp(-dtwDistance(x, prototype_p, band_fraction) / sigma)
// and p = softmax(coef [k, a s + b] + intercept), s the (optional) pose summary of the sequence. Resampling to a
// few frames is what keeps it under 1 ms: the DTW costs go with frames^2 per prototype (200 prototypes: 20 frames
// 0.74 ms per classification, 30 frames 1.04 ms, 60 frames 3.6 ms; docs/MODEL_FORMATS.md has the trade-off).
class DtwKernelClassifier : public ClassifierKind {
 public:
  DtwKernelClassifier() {
    uses_detectors = false;
    uses_sequence = true;
  }
  int frames = 0;
  double band_fraction = 0.2;
  Eigen::VectorXd column_a, column_b;      // per sequence column: x' = a x + b (after resampling)
  double sigma = 1.0;
  std::string prototypes_source;           // the prototypes file (for messages)
  std::vector<cv::Mat> prototypes;         // P, each frames x kSequenceColumns CV_32F, already resampled and scaled
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> prototypes_double;  // the same
  std::vector<std::string> prototype_labels;
  Eigen::VectorXd pose_a, pose_b;          // with a pose_summary: its values scaled a s + b follow the similarities
  Eigen::MatrixXd coef;                    // K x (P + pose_summary.size())
  Eigen::VectorXd intercept;               // K

  std::string kind() const override { return "dtw_kernel"; }
  // The sequence as the prototypes are stored: resampled to `frames` rows, each column scaled, CV_32F.
  cv::Mat prepare(const cv::Mat& encoded) const;
  Eigen::VectorXd similarities(const cv::Mat& encoded) const;  // P values exp(-d_p / sigma)
  Eigen::VectorXd probabilities(const Eigen::VectorXd& x) const override;  // InputError: it needs the sequence
  Eigen::VectorXd sequenceProbabilities(const cv::Mat& encoded) const override;
};

// The kinds makeClassifier knows, in the order they are listed in messages.
std::vector<std::string> classifierKinds();

// Reads classifier.yaml (and the kind's extra files beside it: dtw_kernel's prototypes) and builds the classifier
// of its `kind`. Throws ModelError naming the file and the field (an unknown kind lists the known ones).
std::unique_ptr<ClassifierKind> makeClassifier(const std::string& path);

}  // namespace gesture_learning::recognition
