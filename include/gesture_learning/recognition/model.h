// Inference with an evolved detector bank and a trained classifier, loaded from the files of
// docs/MODEL_FORMATS.md (version 1): affinity matrix -> detector outputs -> class probabilities.
#pragma once

#include "gesture_learning/recognition/affinity.h"
#include "gesture_learning/recognition/classifier.h"
#include "gesture_learning/recognition/pose_summary.h"

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace gesture_learning::recognition {

// detectors.yaml: D single-layer detectors over an S x S substrate, y_d = tanh(bias_d + w_d . x).
struct DetectorBank {
  std::string source;  // file it was read from (for messages)
  int substrate_size = 0;
  Preprocessing preprocessing;
  int seed = 0;
  Eigen::MatrixXd weights;  // D x (S*S), row-major substrate index row * S + col
  Eigen::VectorXd bias;     // D
  std::vector<int> ids;

  int size() const { return static_cast<int>(bias.size()); }
  // x: a preprocessed S x S matrix (CV_32F). Throws InputError when it is not S x S or not finite.
  Eigen::VectorXd evaluate(const cv::Mat& preprocessed) const;
};

// classifier.yaml of kind rprop_mlp (the default): an OpenCV ANN_MLP-equivalent perceptron over the detector
// outputs, then the pose summary.
struct Layer {
  enum class Activation { SigmoidSym, Identity } activation = Activation::SigmoidSym;
  double alpha = 1.0, beta = 1.0;
  Eigen::MatrixXd weights;  // n_out x n_in
  Eigen::VectorXd bias;     // n_out
};

struct Classifier : ClassifierKind {
  Eigen::VectorXd input_a, input_b;    // x' = a .* x + b
  std::vector<Layer> layers;
  Eigen::VectorXd output_a, output_b;  // o = a .* f(u) + b
  double temperature = 1.0;            // softmax p = exp(t o) / sum exp(t o)

  // Raw scaled outputs o (what ANN_MLP::predict returns) for x = [detector outputs, pose summary].
  Eigen::VectorXd outputs(const Eigen::VectorXd& x) const;
  // Class probabilities (softmax of t * o, computed stably). Throws InputError on a wrong input size or NaN.
  Eigen::VectorXd probabilities(const Eigen::VectorXd& x) const override;
  std::string kind() const override { return "rprop_mlp"; }
};
using RpropMlpClassifier = Classifier;

// Readers: every field of the format is checked (format, version, sizes, finiteness, names); ModelError otherwise.
// loadClassifier reads a classifier.yaml of kind rprop_mlp only (any other kind: ModelError naming the field
// 'kind'); makeClassifier (classifier.h) reads every kind.
DetectorBank loadDetectorBank(const std::string& path);
Classifier loadClassifier(const std::string& path);

// What one classification produced (and the intermediate results for debugging / the debug image).
struct Classification {
  std::string label;
  double confidence = 0;
  std::vector<std::string> class_names;
  std::vector<double> probabilities;
  cv::Mat affinity;      // N x N
  cv::Mat preprocessed;  // S x S
  Eigen::VectorXd detector_outputs;
  Eigen::VectorXd pose_summary;  // empty when the model has none
};

// Checks that a bank and a classifier belong together. expected_class_names / expected_substrate_size come from
// the configuration (empty / 0 = accept what the model says). Throws ModelError naming both files.
void checkModel(const DetectorBank& bank, const ClassifierKind& classifier,
                const std::vector<std::string>& expected_class_names = {}, int expected_substrate_size = 0);

// The whole chain. min_frames: segments shorter than this are refused (InputError) because their matrix carries no
// temporal pattern (a 1 x 1 matrix normalises to all zeros); its default is RecognitionConfig's (config.h).
class Recogniser {
 public:
  Recogniser(AffinityParams params, DetectorBank bank, std::shared_ptr<const ClassifierKind> classifier,
             int min_frames);
  Recogniser(AffinityParams params, DetectorBank bank, Classifier classifier, int min_frames)
      : Recogniser(params, std::move(bank), std::make_shared<const Classifier>(std::move(classifier)), min_frames) {}
  Classification classify(const common::FeatureGraphSequence& sequence) const;
  // From an N x N affinity matrix and, when the model has a pose summary, the encoded sequence (encodeSequence);
  // InputError when the model needs the sequence and `encoded` is empty.
  Classification classifyMatrix(const cv::Mat& affinity, const cv::Mat& encoded = cv::Mat()) const;
  const DetectorBank& bank() const { return bank_; }
  const ClassifierKind& classifier() const { return *classifier_; }
  const AffinityParams& params() const { return params_; }

 private:
  AffinityParams params_;
  DetectorBank bank_;
  std::shared_ptr<const ClassifierKind> classifier_;
  int min_frames_;
};

}  // namespace gesture_learning::recognition
