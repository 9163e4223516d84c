// Detector bank + classifier inference against numbers computed independently here, against OpenCV's own
// ANN_MLP, and every bad model file / bad segment the recogniser must refuse with a clear message.
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/synthetic.h"

#include <gtest/gtest.h>
#include "model_file_test.h"
#include <opencv2/ml.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace rec = gesture_learning::recognition;
namespace fs = std::filesystem;

namespace {

const char* kDetectors = R"(format: gesture_learning/detectors
version: 1
substrate_size: 2
preprocessing:
  resize: inter_area
  normalisation: minmax
activation: tanh
seed: 1
detectors:
  - id: 0
    bias: 0.1
    weights: [0.5, -0.25, 0.75, 1.0]
    fitness: 0.3
  - id: 1
    bias: -0.2
    weights: [-1.0, 0.5, 0.5, 0.25]
  - id: 2
    bias: 0.0
    weights: [0.3, 0.3, -0.6, -0.9]
)";

const char* kClassifier = R"(format: gesture_learning/classifier
version: 1
class_names: [hit, hug]
inputs: 3
input_scale:
  - [2.0, 0.1]
  - [1.0, 0.0]
  - [0.5, -0.2]
layers:
  - activation: sigmoid_sym
    alpha: 0.7
    beta: 1.2
    weights: [[0.4, -0.6, 0.2], [-0.3, 0.8, 0.5]]
    bias: [0.05, -0.1]
  - activation: sigmoid_sym
    alpha: 1.0
    beta: 1.0
    weights: [[1.5, -0.7], [-1.1, 0.9]]
    bias: [0.0, 0.2]
output_scale:
  - [1.5, 0.2]
  - [0.8, -0.1]
probabilities:
  method: softmax
  temperature: 3.0
trained_with: {method: rprop, library: opencv ANN_MLP, seed: 1}
)";

using ModelFiles = gesture_learning::test_util::ModelFileTest;

// OpenCV's SIGMOID_SYM exactly as its documentation writes it (the implementation uses the tanh form).
double sigmoidSym(double u, double alpha, double beta) {
  return beta * (1.0 - std::exp(-alpha * u)) / (1.0 + std::exp(-alpha * u));
}

}  // namespace

TEST_F(ModelFiles, InferenceMatchesIndependentComputation) {
  const rec::DetectorBank bank = rec::loadDetectorBank(write("detectors.yaml", kDetectors));
  const rec::Classifier clf = rec::loadClassifier(write("classifier.yaml", kClassifier));
  ASSERT_EQ(bank.size(), 3);
  ASSERT_EQ(bank.substrate_size, 2);
  const rec::Recogniser r(rec::AffinityParams{}, bank, clf, 2);

  // Affinity [[1, .5], [.5, 1]] is already 2 x 2; minmax makes it [[1, 0], [0, 1]] -> x = (1, 0, 0, 1).
  cv::Mat a = (cv::Mat_<float>(2, 2) << 1.f, 0.5f, 0.5f, 1.f);
  const rec::Classification c = r.classifyMatrix(a);

  const double x[4] = {1, 0, 0, 1};
  const double w[3][4] = {{0.5, -0.25, 0.75, 1.0}, {-1.0, 0.5, 0.5, 0.25}, {0.3, 0.3, -0.6, -0.9}};
  const double b[3] = {0.1, -0.2, 0.0};
  double y[3];
  for (int d = 0; d < 3; ++d) {
    double s = b[d];
    for (int i = 0; i < 4; ++i) s += w[d][i] * x[i];
    y[d] = std::tanh(s);
    EXPECT_NEAR(c.detector_outputs[d], y[d], 1e-12);
  }
  const double in[3] = {2.0 * y[0] + 0.1, y[1], 0.5 * y[2] - 0.2};
  const double h0 = sigmoidSym(0.4 * in[0] - 0.6 * in[1] + 0.2 * in[2] + 0.05, 0.7, 1.2);
  const double h1 = sigmoidSym(-0.3 * in[0] + 0.8 * in[1] + 0.5 * in[2] - 0.1, 0.7, 1.2);
  const double o0 = 1.5 * sigmoidSym(1.5 * h0 - 0.7 * h1 + 0.0, 1.0, 1.0) + 0.2;
  const double o1 = 0.8 * sigmoidSym(-1.1 * h0 + 0.9 * h1 + 0.2, 1.0, 1.0) - 0.1;
  const Eigen::VectorXd raw = clf.outputs(c.detector_outputs);
  EXPECT_NEAR(raw[0], o0, 1e-12);
  EXPECT_NEAR(raw[1], o1, 1e-12);
  const double p0 = std::exp(3.0 * o0) / (std::exp(3.0 * o0) + std::exp(3.0 * o1));
  ASSERT_EQ(c.probabilities.size(), 2u);
  EXPECT_NEAR(c.probabilities[0], p0, 1e-12);
  EXPECT_NEAR(c.probabilities[1], 1.0 - p0, 1e-12);
  EXPECT_EQ(c.label, p0 > 0.5 ? "hit" : "hug");
  EXPECT_NEAR(c.confidence, std::max(p0, 1.0 - p0), 1e-12);
  EXPECT_EQ(c.class_names, (std::vector<std::string>{"hit", "hug"}));
}

// The classifier format is ANN_MLP's weights transposed (docs/MODEL_FORMATS.md): a model trained by OpenCV and
// written in that format must predict what OpenCV predicts.
TEST_F(ModelFiles, ClassifierAgreesWithOpenCvAnnMlp) {
  cv::RNG rng(5);
  cv::Mat samples(30, 3, CV_32F), responses(30, 2, CV_32F);
  rng.fill(samples, cv::RNG::UNIFORM, -1, 1);
  for (int i = 0; i < 30; ++i) {
    const bool first = samples.at<float>(i, 0) + 0.5f * samples.at<float>(i, 2) > 0;
    responses.at<float>(i, 0) = first ? 1.f : -1.f;
    responses.at<float>(i, 1) = first ? -1.f : 1.f;
  }
  auto ann = cv::ml::ANN_MLP::create();
  ann->setLayerSizes(std::vector<int>{3, 4, 2});
  ann->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM, 0.9, 1.3);
  ann->setTrainMethod(cv::ml::ANN_MLP::RPROP);
  ann->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, 50, 0));
  ASSERT_TRUE(ann->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses)));

  std::ostringstream y;
  y.precision(17);
  y << "format: gesture_learning/classifier\nversion: 1\nclass_names: [a, b]\ninputs: 3\ninput_scale:\n";
  const cv::Mat is = ann->getWeights(0);
  for (int i = 0; i < 3; ++i) y << "  - [" << is.at<double>(2 * i) << ", " << is.at<double>(2 * i + 1) << "]\n";
  y << "layers:\n";
  for (int l = 1; l <= 2; ++l) {
    const cv::Mat w = ann->getWeights(l);  // (n_in + 1) x n_out, last row = bias
    y << "  - activation: sigmoid_sym\n    alpha: 0.9\n    beta: 1.3\n    weights: [";
    for (int j = 0; j < w.cols; ++j) {
      y << (j ? ", " : "") << "[";
      for (int k = 0; k + 1 < w.rows; ++k) y << (k ? ", " : "") << w.at<double>(k, j);
      y << "]";
    }
    y << "]\n    bias: [";
    for (int j = 0; j < w.cols; ++j) y << (j ? ", " : "") << w.at<double>(w.rows - 1, j);
    y << "]\n";
  }
  const cv::Mat os = ann->getWeights(3);
  y << "output_scale:\n";
  for (int j = 0; j < 2; ++j) y << "  - [" << os.at<double>(2 * j) << ", " << os.at<double>(2 * j + 1) << "]\n";
  y << "probabilities: {method: softmax, temperature: 1.0}\n";
  const rec::Classifier clf = rec::loadClassifier(write("opencv_classifier.yaml", y.str()));

  cv::Mat predicted;
  ann->predict(samples, predicted);
  double worst = 0;
  for (int i = 0; i < samples.rows; ++i) {
    Eigen::VectorXd x(3);
    for (int k = 0; k < 3; ++k) x[k] = samples.at<float>(i, k);
    const Eigen::VectorXd o = clf.outputs(x);
    for (int j = 0; j < 2; ++j) worst = std::max(worst, std::fabs(o[j] - predicted.at<float>(i, j)));
  }
  EXPECT_LT(worst, 1e-5) << "C++ inference differs from cv::ml::ANN_MLP::predict";
}

TEST_F(ModelFiles, BadModelFilesAreClearErrors) {
  expectModelError([&] { rec::loadDetectorBank((dir_ / "nope.yaml").string()); }, {"nope.yaml", "cannot open"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", "format: [unclosed\n")); }, {"d.yaml", "YAML"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", kClassifier)); }, {"d.yaml", "'format'"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "version: 1", "version: 2"))); },
                   {"d.yaml", "'version'", "version 2"});
  // A bank declared for S = 3 whose detectors hold 2 x 2 weights: evolved for another substrate size.
  expectModelError(
      [&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "substrate_size: 2", "substrate_size: 3"))); },
      {"d.yaml", "detectors[0].weights", "another substrate size"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "-0.25", ".nan"))); },
                   {"d.yaml", "detectors[0].weights[1]", "not finite"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "bias: -0.2", "bias: abc"))); },
                   {"d.yaml", "detectors[1].bias", "not a number"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "minmax", "zscore"))); },
                   {"preprocessing.normalisation"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "id: 1", "id: 0"))); },
                   {"detectors[1].id", "twice"});

  expectModelError([&] { rec::loadClassifier(write("c.yaml", edit(kClassifier, "[hit, hug]", "[hit, hit]"))); },
                   {"c.yaml", "class_names", "twice"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", edit(kClassifier, "[hit, hug]", "[hit, hug, x]"))); },
                   {"c.yaml", "layers", "3 classes"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", edit(kClassifier, "[0.4, -0.6, 0.2]", "[0.4, -0.6]"))); },
                   {"c.yaml", "layers[0].weights[0]", "columns"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", edit(kClassifier, "inputs: 3", "inputs: 4"))); },
                   {"c.yaml", "input_scale"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", edit(kClassifier, "alpha: 0.7", "alpha: .inf"))); },
                   {"c.yaml", "layers[0].alpha", "not finite"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", edit(kClassifier, "temperature: 3.0", "temperature: 0"))); },
                   {"probabilities.temperature"});

  // bad-input paths no test reached before
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", "- 1\n- 2\n")); }, {"d.yaml", "mapping"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", "just text\n")); }, {"c.yaml", "mapping"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "substrate_size: 2", "substrate_size: 0"))); },
                   {"d.yaml", "substrate_size"});
  expectModelError(
      [&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "substrate_size: 2", "substrate_size: 2000"))); },
      {"d.yaml", "substrate_size"});
  expectModelError([&] {
    const std::string text = kDetectors;
    rec::loadDetectorBank(write("d.yaml", text.substr(0, text.find("detectors:")) + "detectors: []\n"));
  }, {"d.yaml", "detectors"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "activation: tanh", "activation: relu"))); },
                   {"d.yaml", "activation"});
  expectModelError([&] { rec::loadDetectorBank(write("d.yaml", edit(kDetectors, "inter_area", "cubic"))); },
                   {"d.yaml", "preprocessing.resize"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", edit(kClassifier, "method: softmax", "method: argmax"))); },
                   {"c.yaml", "probabilities.method"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", edit(kClassifier, "activation: sigmoid_sym", "activation: relu"))); },
                   {"c.yaml", "layers[0].activation"});
}

TEST_F(ModelFiles, OverflowingOutputsAreAnErrorNotNaNProbabilities) {
  // Finite but huge: output_scale 1e308 made inf - inf in the softmax, and NaN probabilities were published.
  const rec::Classifier c = rec::loadClassifier(
      write("c.yaml", edit(edit(kClassifier, "[1.5, 0.2]", "[1e308, 1e308]"), "[0.8, -0.1]", "[1e308, 1e308]")));
  try {
    const Eigen::VectorXd p = c.probabilities(Eigen::Vector3d(0.3, -0.2, 0.9));
    ADD_FAILURE() << "probabilities " << p.transpose();
  } catch (const rec::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

TEST_F(ModelFiles, MismatchedBankAndClassifierAreRefused) {
  const rec::DetectorBank bank = rec::loadDetectorBank(write("detectors.yaml", kDetectors));
  std::string c4 = edit(kClassifier, "inputs: 3", "inputs: 4");
  c4 = edit(c4, "  - [0.5, -0.2]\n", "  - [0.5, -0.2]\n  - [1.0, 0.0]\n");
  c4 = edit(c4, "[[0.4, -0.6, 0.2], [-0.3, 0.8, 0.5]]", "[[0.4, -0.6, 0.2, 0.1], [-0.3, 0.8, 0.5, 0.1]]");
  const rec::Classifier four = rec::loadClassifier(write("classifier4.yaml", c4));
  expectModelError([&] { rec::checkModel(bank, four); }, {"classifier4.yaml", "'inputs'", "4 inputs", "3 detectors"});
  expectModelError([&] { rec::Recogniser(rec::AffinityParams{}, bank, four, 3); }, {"not trained together"});
  const rec::Classifier clf = rec::loadClassifier(write("classifier.yaml", kClassifier));
  expectModelError([&] { rec::checkModel(bank, clf, {}, 10); }, {"detectors.yaml", "substrate_size", "S = 2", "S = 10"});
  expectModelError([&] { rec::checkModel(bank, clf, {"hug", "hit"}); }, {"class_names", "[hit, hug]", "[hug, hit]"});
  EXPECT_NO_THROW(rec::checkModel(bank, clf, {"hit", "hug"}, 2));
}

TEST_F(ModelFiles, BadSegmentsAreClearErrors) {
  const rec::Recogniser r(rec::AffinityParams{}, rec::loadDetectorBank(write("d.yaml", kDetectors)),
                          rec::loadClassifier(write("c.yaml", kClassifier)), 3);
  const auto message = [&](const gesture_learning::common::FeatureGraphSequence& s) {
    try {
      r.classify(s);
    } catch (const rec::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}).find("empty segment"), std::string::npos);
  EXPECT_NE(message(rec::syntheticGesture("hit", 1)).find("min_frames = 3"), std::string::npos);
  auto nan = rec::syntheticGesture("hit", 10);
  nan[4].edges[1].angle = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(message(nan).find("frame 4, edge 1: angle is nan"), std::string::npos) << message(nan);
  // A matrix of another size than the bank's substrate goes through preprocess; a raw detector call is checked.
  EXPECT_THROW(r.bank().evaluate(cv::Mat(3, 3, CV_32F, cv::Scalar(0))), rec::InputError);
  EXPECT_THROW(dynamic_cast<const rec::Classifier&>(r.classifier()).outputs(Eigen::VectorXd::Zero(5)), rec::InputError);
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(3);
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(r.classifier().probabilities(bad), rec::InputError);
  // A good segment: probabilities form a distribution.
  const rec::Classification c = r.classify(rec::syntheticGesture("hug", 20));
  EXPECT_NEAR(c.probabilities[0] + c.probabilities[1], 1.0, 1e-12);
  EXPECT_EQ(c.affinity.rows, 20);
  EXPECT_EQ(c.preprocessed.rows, 2);
}

// config/recognition.yaml is the one place of the constants: it must load, and its values must be the code's
// defaults (so a tool without --config and the nodelet with the file loaded agree).
TEST_F(ModelFiles, ShippedConfigLoadsAndMatchesTheDefaults) {
  const std::string path = std::string(GL_SOURCE_DIR) + "/config/recognition.yaml";
  const rec::RecognitionConfig c = rec::loadRecognitionConfig(path);
  const rec::AffinityParams d;
  EXPECT_EQ(c.affinity.position_weight, d.position_weight);
  EXPECT_EQ(c.affinity.length_weight, d.length_weight);
  EXPECT_EQ(c.affinity.angle_weight, d.angle_weight);
  EXPECT_EQ(c.affinity.missing_vertex_cost, d.missing_vertex_cost);
  EXPECT_EQ(c.affinity.missing_edge_cost, d.missing_edge_cost);
  EXPECT_EQ(c.affinity.detail_weight, d.detail_weight);
  EXPECT_EQ(c.affinity.max_details_per_hand, d.max_details_per_hand);
  EXPECT_EQ(c.affinity.sigma, d.sigma);
  EXPECT_EQ(c.affinity.threshold, d.threshold);
  EXPECT_EQ(c.min_frames, rec::RecognitionConfig{}.min_frames);
  EXPECT_EQ(c.dtw_band_fraction, rec::RecognitionConfig{}.dtw_band_fraction);

  expectModelError([&] { rec::loadRecognitionConfig(write("r.yaml", "affinity: {sigma: 0}\n")); },
                   {"r.yaml", "affinity/sigma"});
  expectModelError([&] { rec::loadRecognitionConfig(write("r.yaml", "affinity: {threshold: abc}\n")); },
                   {"r.yaml", "'affinity/threshold'"});
  expectModelError([&] { rec::loadRecognitionConfig(write("r.yaml", "affinity: {max_details_per_hand: 20}\n")); },
                   {"max_details_per_hand"});
  expectModelError([&] { rec::loadRecognitionConfig(write("r.yaml", "dtw: {band_fraction: -1}\n")); },
                   {"dtw/band_fraction"});
  expectModelError([&] { rec::loadRecognitionConfig((dir_ / "none.yaml").string()); }, {"cannot open"});
}
