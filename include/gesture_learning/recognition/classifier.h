// The classifier seam: classifier.yaml names its `kind` (absent = rprop_mlp, the thesis' network), and
// makeClassifier builds the reader of that kind. Every kind takes the same input vector, the detector outputs
// then the pose summary (docs/MODEL_FORMATS.md), and returns class probabilities. A new kind is one class derived
// from ClassifierKind, its reader, and one line in makeClassifier's table (src/recognition/classifier.cpp).
#pragma once

#include "gesture_learning/recognition/pose_summary.h"

#include <Eigen/Dense>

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

  virtual std::string kind() const = 0;
  // x = [detector outputs, pose summary]. A model with uses_detectors false reads the last `inputs` values (the
  // pose summary); otherwise x must have exactly `inputs` values. Throws InputError on a wrong size, a NaN input
  // or outputs that are not finite.
  virtual Eigen::VectorXd probabilities(const Eigen::VectorXd& x) const = 0;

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

// The kinds makeClassifier knows, in the order they are listed in messages.
std::vector<std::string> classifierKinds();

// Reads classifier.yaml and builds the classifier of its `kind`. Throws ModelError naming the file and the field
// (an unknown kind lists the known ones).
std::unique_ptr<ClassifierKind> makeClassifier(const std::string& path);

}  // namespace gesture_learning::recognition
