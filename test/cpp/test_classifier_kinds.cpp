// The classifier seam (classifier.h): classifier.yaml's `kind` picks the reader, a file without it is the
// rprop_mlp of before, the lda kind computes softmax(coef (a x + b) + intercept), on the detectors and the pose
// summary or on the pose summary alone, and the dtw_kernel kind softmax(coef k + intercept) over DTW similarities
// to the prototypes of its second file. Every bad file is a ModelError naming the file and the field.
#include "gesture_learning/recognition/classifier.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/sequences.h"
#include "gesture_learning/recognition/synthetic.h"

#include <gtest/gtest.h>
#include "model_file_test.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>

namespace rec = gesture_learning::recognition;

namespace {

const char* kBank = R"(format: gesture_learning/detectors
version: 1
substrate_size: 2
preprocessing: {resize: inter_area, normalisation: minmax}
activation: tanh
detectors:
  - {id: 0, bias: 0.1, weights: [0.5, -0.25, 0.75, 1.0]}
  - {id: 1, bias: -0.2, weights: [-1.0, 0.5, 0.5, 0.25]}
)";

// Two detectors, then a 1-bin summary of the left hand (x, y): 4 inputs, 3 classes.
const char* kLda = R"(format: gesture_learning/classifier
version: 1
kind: lda
class_names: [hit, hug, wave]
inputs: 4
pose_summary: {time_bins: 1, vertices: [left_hand]}
input_scale: [[2.0, 0.1], [1.0, 0.0], [0.5, -0.2], [1.0, 0.3]]
coef:
  - [0.4, -0.6, 0.2, 1.0]
  - [-0.3, 0.8, 0.5, -0.5]
  - [0.0, 0.1, -1.0, 0.25]
intercept: [0.05, -0.1, 0.2]
trained_with: {method: lda}
)";

const char* kMlp = R"(format: gesture_learning/classifier
version: 1
class_names: [hit, hug]
inputs: 2
input_scale: [[1.0, 0.0], [1.0, 0.0]]
layers:
  - {activation: identity, weights: [[1.0, -1.0], [-1.0, 1.0]], bias: [0.0, 0.0]}
output_scale: [[1.0, 0.0], [1.0, 0.0]]
probabilities: {method: softmax, temperature: 1.0}
)";

// kind dtw_kernel: 3 frames, 2 prototypes (one per class); column_scale doubles column 19 (left_hand_x) and shifts
// column 22 (right_hand_x), the others pass unchanged.
std::string dtwKernel() {
  std::string scale = "[";
  for (int c = 0; c < rec::kSequenceColumns; ++c)
    scale += std::string(c ? ", " : "") + (c == 19 ? "[2.0, 0.0]" : c == 22 ? "[1.0, -0.5]" : "[1.0, 0.0]");
  return R"(format: gesture_learning/classifier
version: 1
kind: dtw_kernel
class_names: [hit, hug]
inputs: 34
frames: 3
band_fraction: 0.5
column_scale: )" + scale + R"(]
sigma: 0.7
prototypes_file: protos.yaml
prototypes: 2
coef:
  - [1.5, -0.5]
  - [-1.0, 2.0]
intercept: [0.1, -0.2]
trained_with: {method: hand-made}
)";
}

// Prototype p: column 19 holds p + frame / 2, column 22 holds 1 - p, the rest 0.
std::string prototypes(int frames = 3, int columns = 34, int count = 2) {
  std::string t = "format: gesture_learning/prototypes\nversion: 1\nframes: " + std::to_string(frames) +
                  "\ncolumns: " + std::to_string(columns) + "\nlabels: [hit, hug]\nsequences:\n";
  for (int p = 0; p < count; ++p) {
    t += "  - [";
    for (int f = 0; f < frames; ++f)
      for (int c = 0; c < columns; ++c) {
        const double v = c == 19 ? p + f / 2.0 : c == 22 ? 1.0 - p : 0.0;
        t += (f || c ? ", " : "") + std::to_string(v);
      }
    t += "]\n";
  }
  return t;
}

using ClassifierKinds = gesture_learning::test_util::ModelFileTest;

}  // namespace

TEST_F(ClassifierKinds, AFileWithoutKindIsTheRpropMlp) {
  const auto c = rec::makeClassifier(write("c.yaml", kMlp));
  EXPECT_EQ(c->kind(), "rprop_mlp");
  EXPECT_NE(dynamic_cast<const rec::Classifier*>(c.get()), nullptr);
  const auto named = rec::makeClassifier(write("c2.yaml", edit(kMlp, "version: 1\n", "version: 1\nkind: rprop_mlp\n")));
  const Eigen::Vector2d x(0.3, -0.4);
  EXPECT_EQ(c->probabilities(x), named->probabilities(x));
  EXPECT_EQ(rec::loadClassifier(write("c3.yaml", kMlp)).probabilities(x), c->probabilities(x));
  EXPECT_EQ(rec::classifierKinds(), (std::vector<std::string>{"rprop_mlp", "lda", "dtw_kernel"}));
}

TEST_F(ClassifierKinds, LdaIsSoftmaxOfItsLinearDecisionFunction) {
  const auto c = rec::makeClassifier(write("lda.yaml", kLda));
  ASSERT_EQ(c->kind(), "lda");
  EXPECT_TRUE(c->uses_detectors);
  EXPECT_EQ(c->pose_summary.size(), 2);
  const Eigen::Vector4d x(0.5, -0.25, 1.5, -0.75);
  const double s[4] = {2.0 * 0.5 + 0.1, -0.25, 0.5 * 1.5 - 0.2, -0.75 + 0.3};
  const double w[3][4] = {{0.4, -0.6, 0.2, 1.0}, {-0.3, 0.8, 0.5, -0.5}, {0.0, 0.1, -1.0, 0.25}};
  const double b[3] = {0.05, -0.1, 0.2};
  double d[3], z = 0;
  for (int k = 0; k < 3; ++k) {
    d[k] = b[k];
    for (int i = 0; i < 4; ++i) d[k] += w[k][i] * s[i];
    z += std::exp(d[k]);
  }
  const Eigen::VectorXd p = c->probabilities(x);
  ASSERT_EQ(p.size(), 3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], std::exp(d[k]) / z, 1e-14);
  EXPECT_THROW(c->probabilities(Eigen::Vector3d(0, 0, 0)), rec::InputError);
  Eigen::Vector4d bad = x;
  bad[2] = std::nan("");
  EXPECT_THROW(c->probabilities(bad), rec::InputError);
}

TEST_F(ClassifierKinds, LdaRunsInTheRecogniser) {
  const rec::DetectorBank bank = rec::loadDetectorBank(write("d.yaml", kBank));
  const rec::Recogniser r(rec::AffinityParams{}, bank, rec::makeClassifier(write("lda.yaml", kLda)), 3);
  const rec::Classification c = r.classify(rec::syntheticGesture("hug", 20));
  ASSERT_EQ(c.probabilities.size(), 3u);
  EXPECT_NEAR(c.probabilities[0] + c.probabilities[1] + c.probabilities[2], 1.0, 1e-12);
  EXPECT_EQ(c.pose_summary.size(), 2);
  EXPECT_EQ(r.classifier().kind(), "lda");
}

TEST_F(ClassifierKinds, LdaOnThePoseSummaryAloneReadsTheLastInputs) {
  std::string text = edit(kLda, "kind: lda\n", "kind: lda\ninputs_from: pose_summary\n");
  text = edit(text, "inputs: 4", "inputs: 2");
  text = edit(text, "[[2.0, 0.1], [1.0, 0.0], [0.5, -0.2], [1.0, 0.3]]", "[[0.5, -0.2], [1.0, 0.3]]");
  text = edit(text, "[0.4, -0.6, 0.2, 1.0]", "[0.2, 1.0]");
  text = edit(text, "[-0.3, 0.8, 0.5, -0.5]", "[0.5, -0.5]");
  text = edit(text, "[0.0, 0.1, -1.0, 0.25]", "[-1.0, 0.25]");
  const auto pose = rec::makeClassifier(write("pose.yaml", text));
  const auto full = rec::makeClassifier(write("lda.yaml", kLda));
  EXPECT_FALSE(pose->uses_detectors);
  // The same pose summary, other detector outputs: the pose-only model does not change.
  const Eigen::VectorXd a = pose->probabilities(Eigen::Vector4d(0.5, -0.25, 1.5, -0.75));
  const Eigen::VectorXd b = pose->probabilities(Eigen::Vector4d(-0.9, 0.8, 1.5, -0.75));
  EXPECT_EQ(a, b);
  EXPECT_NE(full->probabilities(Eigen::Vector4d(0.5, -0.25, 1.5, -0.75)),
            full->probabilities(Eigen::Vector4d(-0.9, 0.8, 1.5, -0.75)));
  const rec::DetectorBank bank = rec::loadDetectorBank(write("d.yaml", kBank));
  EXPECT_NO_THROW(rec::checkModel(bank, *pose));
  std::shared_ptr<const rec::ClassifierKind> shared = rec::makeClassifier(write("pose2.yaml", text));
  const rec::Recogniser r(rec::AffinityParams{}, bank, shared, 3);
  EXPECT_EQ(r.classify(rec::syntheticGesture("hit", 12)).probabilities.size(), 3u);
  // inputs must be the pose summary's size
  expectModelError([&] { rec::makeClassifier(write("p.yaml", edit(text, "time_bins: 1", "time_bins: 2"))); },
                   {"p.yaml", "'inputs'", "pose summary alone"});
}

TEST_F(ClassifierKinds, BadKindsAndFieldsAreClearErrors) {
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "kind: lda", "kind: svm"))); },
                   {"c.yaml", "'kind'", "unknown kind 'svm'", "rprop_mlp, lda, dtw_kernel"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "kind: lda", "kind: [lda]"))); },
                   {"c.yaml", "'kind'"});
  expectModelError([&] { rec::loadClassifier(write("c.yaml", kLda)); }, {"c.yaml", "'kind'", "'lda'"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "intercept: [0.05, -0.1, 0.2]\n", ""))); },
                   {"c.yaml", "'intercept'", "missing"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "coef:", "coefficients:"))); },
                   {"c.yaml", "'coef'", "missing"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "  - [0.0, 0.1, -1.0, 0.25]\n", ""))); },
                   {"c.yaml", "'coef'", "2 rows", "3 classes"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "[0.4, -0.6, 0.2, 1.0]", "[0.4, -0.6]"))); },
                   {"c.yaml", "coef[0]", "expected 4 numbers"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "-0.3, 0.8", "-0.3, .nan"))); },
                   {"c.yaml", "coef[1][1]", "not finite"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "[0.05, -0.1, 0.2]", "[0.05, -0.1]"))); },
                   {"c.yaml", "'intercept'", "expected 3 numbers"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "[1.0, 0.3]]", "[1.0]]"))); },
                   {"c.yaml", "input_scale[3]"});
  expectModelError(
      [&] { rec::makeClassifier(write("c.yaml", edit(kLda, "kind: lda\n", "kind: lda\ninputs_from: detectors\n"))); },
      {"c.yaml", "'inputs_from'", "'detectors'"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(kLda, "left_hand", "left_foot"))); },
                   {"c.yaml", "pose_summary.vertices[0]"});
  // A bank of another size than the lda model was trained with.
  const rec::DetectorBank bank = rec::loadDetectorBank(write("d.yaml", kBank));
  const auto three = rec::makeClassifier(write("c3.yaml", edit(edit(edit(edit(edit(kLda, "inputs: 4", "inputs: 5"),
      "[1.0, 0.3]]", "[1.0, 0.3], [1.0, 0.0]]"), "[0.4, -0.6, 0.2, 1.0]", "[0.4, -0.6, 0.2, 1.0, 0.0]"),
      "[-0.3, 0.8, 0.5, -0.5]", "[-0.3, 0.8, 0.5, -0.5, 0.0]"), "[0.0, 0.1, -1.0, 0.25]", "[0.0, 0.1, -1.0, 0.25, 0.0]")));
  expectModelError([&] { rec::checkModel(bank, *three); }, {"c3.yaml", "'inputs'", "not trained together"});
}

TEST_F(ClassifierKinds, OverflowingDecisionsAreAnErrorNotNaN) {
  const auto c = rec::makeClassifier(
      write("c.yaml", edit(edit(kLda, "[0.4, -0.6, 0.2, 1.0]", "[1e308, 1e308, 1e308, 1e308]"),
                           "[-0.3, 0.8, 0.5, -0.5]", "[1e308, 1e308, 1e308, 1e308]")));
  try {
    c->probabilities(Eigen::Vector4d(1, 1, 1, 1));
    ADD_FAILURE() << "no InputError";
  } catch (const rec::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml"), std::string::npos) << e.what();
  }
}

TEST_F(ClassifierKinds, DtwKernelIsSoftmaxOverDtwSimilaritiesToItsPrototypes) {
  write("protos.yaml", prototypes());
  const auto c = rec::makeClassifier(write("dtw.yaml", dtwKernel()));
  ASSERT_EQ(c->kind(), "dtw_kernel");
  EXPECT_TRUE(c->uses_sequence);
  EXPECT_FALSE(c->uses_detectors);
  const auto& k = dynamic_cast<const rec::DtwKernelClassifier&>(*c);
  ASSERT_EQ(k.prototypes.size(), 2u);
  EXPECT_EQ(k.prototype_labels, (std::vector<std::string>{"hit", "hug"}));
  EXPECT_FLOAT_EQ(k.prototypes[1].at<float>(2, 19), 2.0f);
  // A 7-frame sequence: resampled to 3 frames (INTER_AREA), column 19 doubled, column 22 shifted by -0.5.
  cv::Mat seq = cv::Mat::zeros(7, rec::kSequenceColumns, CV_32F);
  for (int f = 0; f < 7; ++f) seq.at<float>(f, 19) = 0.1f * f, seq.at<float>(f, 22) = 0.3f;
  cv::Mat r;
  cv::resize(seq, r, cv::Size(rec::kSequenceColumns, 3), 0, 0, cv::INTER_AREA);
  for (int f = 0; f < 3; ++f) {
    r.at<float>(f, 19) = static_cast<float>(2.0 * r.at<float>(f, 19));
    r.at<float>(f, 22) = static_cast<float>(r.at<float>(f, 22) - 0.5);
  }
  const cv::Mat prepared = k.prepare(seq);
  ASSERT_EQ(prepared.rows, 3);
  EXPECT_EQ(cv::norm(prepared, r, cv::NORM_INF), 0.0);
  double d[2], z = 0;
  const double coef[2][2] = {{1.5, -0.5}, {-1.0, 2.0}}, b[2] = {0.1, -0.2};
  double s[2];
  for (int p = 0; p < 2; ++p) s[p] = std::exp(-rec::dtwDistance(r, k.prototypes[p], 0.5) / 0.7);
  for (int j = 0; j < 2; ++j) z += std::exp(d[j] = b[j] + coef[j][0] * s[0] + coef[j][1] * s[1]);
  const Eigen::VectorXd p = c->sequenceProbabilities(seq);
  ASSERT_EQ(p.size(), 2);
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(p[j], std::exp(d[j]) / z, 1e-14);
  // It needs the sequence: detector outputs are refused, and the other kinds refuse a sequence.
  EXPECT_THROW(c->probabilities(Eigen::Vector2d(0, 0)), rec::InputError);
  EXPECT_THROW(rec::makeClassifier(write("lda.yaml", kLda))->sequenceProbabilities(seq), rec::InputError);
  EXPECT_THROW(c->sequenceProbabilities(cv::Mat::zeros(4, 33, CV_32F)), rec::InputError);
  seq.at<float>(2, 5) = std::nanf("");
  EXPECT_THROW(c->sequenceProbabilities(seq), rec::InputError);
}

TEST_F(ClassifierKinds, DtwKernelRunsInTheRecogniserOnTheSequence) {
  write("protos.yaml", prototypes());
  const rec::DetectorBank bank = rec::loadDetectorBank(write("d.yaml", kBank));
  std::shared_ptr<const rec::ClassifierKind> c = rec::makeClassifier(write("dtw.yaml", dtwKernel()));
  EXPECT_NO_THROW(rec::checkModel(bank, *c, {"hit", "hug"}));   // any bank: it does not read the detectors
  const rec::Recogniser r(rec::AffinityParams{}, bank, c, 3);
  const auto gesture = rec::syntheticGesture("hug", 20);
  const rec::Classification out = r.classify(gesture);
  const Eigen::VectorXd p = c->sequenceProbabilities(rec::encodeSequence(gesture));
  ASSERT_EQ(out.probabilities.size(), 2u);
  for (int j = 0; j < 2; ++j) EXPECT_EQ(out.probabilities[j], p[j]);
  // From a matrix alone it cannot classify: the error names the file and what is missing.
  try {
    r.classifyMatrix(out.affinity);
    ADD_FAILURE() << "no InputError";
  } catch (const rec::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dtw.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sequence"), std::string::npos) << e.what();
  }
}

TEST_F(ClassifierKinds, BadDtwKernelFilesAreClearErrors) {
  write("protos.yaml", prototypes());
  const std::string good = dtwKernel();
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(good, "inputs: 34", "inputs: 33"))); },
                   {"c.yaml", "'inputs'", "34 columns"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(good, "frames: 3", "frames: 1"))); },
                   {"c.yaml", "'frames'"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(good, "sigma: 0.7", "sigma: 0"))); },
                   {"c.yaml", "'sigma'", "positive"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(good, "sigma: 0.7\n", ""))); },
                   {"c.yaml", "'sigma'", "missing"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(good, "[1.5, -0.5]", "[1.5]"))); },
                   {"c.yaml", "coef[0]", "expected 2 numbers"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(good, "[2.0, 0.0]", "[2.0]"))); },
                   {"c.yaml", "column_scale[19]"});
  expectModelError(
      [&] { rec::makeClassifier(write("c.yaml", edit(good, "protos.yaml", "../protos.yaml"))); },
      {"c.yaml", "'prototypes_file'"});
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(good, "inputs: 34\n",
                                                                  "inputs: 34\npose_summary: {time_bins: 1, "
                                                                  "vertices: [left_hand]}\n"))); },
                   {"c.yaml", "'pose_scale'", "missing"});
  // The prototypes file: missing, truncated (one prototype less), of other columns or frames, not one of them.
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(good, "protos.yaml", "other.yaml"))); },
                   {"other.yaml", "missing", "prototypes_file"});
  write("protos.yaml", prototypes(3, 34, 1));
  expectModelError([&] { rec::makeClassifier(write("c.yaml", good)); },
                   {"protos.yaml", "'sequences'", "expected 2 prototypes", "got 1"});
  write("protos.yaml", prototypes(3, 33, 2));
  expectModelError([&] { rec::makeClassifier(write("c.yaml", good)); }, {"protos.yaml", "'columns'", "33"});
  write("protos.yaml", edit(prototypes(), "[0.000000, ", "["));    // a row one value short
  expectModelError([&] { rec::makeClassifier(write("c.yaml", good)); },
                   {"protos.yaml", "sequences[0]", "expected 102 numbers"});
  write("protos.yaml", prototypes(4, 34, 2));
  expectModelError([&] { rec::makeClassifier(write("c.yaml", good)); }, {"protos.yaml", "'frames'", "is 4"});
  write("protos.yaml", edit(prototypes(), "[hit, hug]", "[hit, wave]"));
  expectModelError([&] { rec::makeClassifier(write("c.yaml", good)); }, {"protos.yaml", "labels[1]", "'wave'"});
  write("protos.yaml", edit(prototypes(), "gesture_learning/prototypes", "gesture_learning/sequence"));
  expectModelError([&] { rec::makeClassifier(write("c.yaml", good)); }, {"protos.yaml", "'format'"});
  std::string cut = prototypes();
  write("protos.yaml", cut.substr(0, cut.size() - 200));    // the file ends inside a list
  expectModelError([&] { rec::makeClassifier(write("c.yaml", good)); }, {"protos.yaml"});
}

TEST_F(ClassifierKinds, DtwKernelWithAPoseSummaryAppendsItsScaledValues) {
  write("protos.yaml", prototypes());
  std::string text = edit(dtwKernel(), "inputs: 34\n",
                          "inputs: 34\npose_summary: {time_bins: 1, vertices: [left_hand]}\n"
                          "pose_scale: [[2.0, 0.5], [-1.0, 0.25]]\n");
  text = edit(edit(text, "[1.5, -0.5]", "[1.5, -0.5, 0.3, -0.2]"), "[-1.0, 2.0]", "[-1.0, 2.0, -0.4, 0.1]");
  const auto c = rec::makeClassifier(write("dtw.yaml", text));
  const auto plain = rec::makeClassifier(write("plain.yaml", dtwKernel()));
  const auto& k = dynamic_cast<const rec::DtwKernelClassifier&>(*c);
  const cv::Mat seq = rec::encodeSequence(rec::syntheticGesture("hit", 9));
  const Eigen::VectorXd s = rec::poseSummary(seq, c->pose_summary);
  ASSERT_EQ(s.size(), 2);
  const Eigen::VectorXd sim = k.similarities(seq);
  double d[2], z = 0;
  const double coef[2][4] = {{1.5, -0.5, 0.3, -0.2}, {-1.0, 2.0, -0.4, 0.1}}, b[2] = {0.1, -0.2};
  const double f[4] = {sim[0], sim[1], 2.0 * s[0] + 0.5, -s[1] + 0.25};
  for (int j = 0; j < 2; ++j) {
    d[j] = b[j];
    for (int i = 0; i < 4; ++i) d[j] += coef[j][i] * f[i];
    z += std::exp(d[j]);
  }
  const Eigen::VectorXd p = c->sequenceProbabilities(seq);
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(p[j], std::exp(d[j]) / z, 1e-14);
  EXPECT_NE(p, plain->sequenceProbabilities(seq));
  expectModelError([&] { rec::makeClassifier(write("c.yaml", edit(text, "[1.5, -0.5, 0.3, -0.2]", "[1.5, -0.5]"))); },
                   {"c.yaml", "coef[0]", "expected 4 numbers"});
}
