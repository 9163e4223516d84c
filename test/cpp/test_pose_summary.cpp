// The pose summary against hand-computed numbers, and a classifier that takes it: read from classifier.yaml,
// checked against its bank, fed from the segment's own sequence (and refused without one).
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/pose_summary.h"
#include "gesture_learning/recognition/sequences.h"
#include "gesture_learning/recognition/synthetic.h"

#include <gtest/gtest.h>
#include "temp_dir_test.h"

#include <filesystem>
#include <fstream>

namespace rec = gesture_learning::recognition;
namespace fs = std::filesystem;
using gesture_learning::common::VertexKind;

namespace {

constexpr int kLeftHand = 6;  // VertexKind::LeftHand: columns 18 (present), 19 (x), 20 (y)

cv::Mat emptyRows(int n) { return cv::Mat::zeros(n, rec::kSequenceColumns, CV_32F); }

void setVertex(cv::Mat& m, int row, int kind, float x, float y) {
  m.at<float>(row, 3 * kind) = 1.f;
  m.at<float>(row, 3 * kind + 1) = x;
  m.at<float>(row, 3 * kind + 2) = y;
}

// A bank of one detector over a 2 x 2 substrate and a classifier over it plus a 1-bin summary of the left hand.
const char* kBank = R"(format: gesture_learning/detectors
version: 1
substrate_size: 2
preprocessing: {resize: inter_area, normalisation: minmax}
activation: tanh
detectors:
  - {id: 0, bias: 0.0, weights: [0.5, 0.5, 0.5, 0.5]}
)";

// Class 'left' wins when the left hand's mean x is negative: the output is driven by input 1 (its x) alone.
const char* kClassifier = R"(format: gesture_learning/classifier
version: 1
class_names: [left, right]
inputs: 3
pose_summary: {time_bins: 1, vertices: [left_hand]}
input_scale: [[1.0, 0.0], [1.0, 0.0], [1.0, 0.0]]
layers:
  - {activation: sigmoid_sym, alpha: 1.0, beta: 1.0, weights: [[0.0, -4.0, 0.0], [0.0, 4.0, 0.0]], bias: [0.0, 0.0]}
output_scale: [[1.0, 0.0], [1.0, 0.0]]
probabilities: {method: softmax, temperature: 1.0}
)";

using PoseSummaryModel = gesture_learning::test_util::TempDirTest;

}  // namespace

TEST(PoseSummary, MeansOfPresentFramesPerBin) {
  cv::Mat m = emptyRows(4);
  setVertex(m, 0, kLeftHand, 1.f, 2.f);
  setVertex(m, 1, kLeftHand, 3.f, 4.f);   // bin 0 = frames 0, 1: mean (2, 3)
  setVertex(m, 3, kLeftHand, -1.f, 0.5f); // bin 1 = frames 2, 3: only frame 3 present
  const rec::PoseSummary spec{2, {VertexKind::LeftHand, VertexKind::RightHand}};
  const Eigen::VectorXd s = rec::poseSummary(m, spec);
  ASSERT_EQ(s.size(), 8);
  const double want[8] = {2, 3, 0, 0, -1, 0.5, 0, 0};  // right hand never present: (0, 0)
  for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(s[i], want[i]) << i;
}

TEST(PoseSummary, SpreadsFollowTheMeansInTheSameOrder) {
  cv::Mat m = emptyRows(4);
  setVertex(m, 0, kLeftHand, 1.f, 2.f);
  setVertex(m, 1, kLeftHand, 3.f, 4.f);   // bin 0: x in {1, 3}, y in {2, 4}: population std 1 and 1
  setVertex(m, 3, kLeftHand, -1.f, 0.5f); // bin 1: one frame: std 0
  const rec::PoseSummary spec{2, {VertexKind::LeftHand, VertexKind::RightHand}, true};
  const Eigen::VectorXd s = rec::poseSummary(m, spec);
  ASSERT_EQ(s.size(), 16);
  const double want[16] = {2, 3, 0, 0, -1, 0.5, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 16; ++i) EXPECT_DOUBLE_EQ(s[i], want[i]) << i;
}

TEST(PoseSummary, ShortSegmentsRepeatFramesRatherThanLeaveABinEmpty) {
  cv::Mat m = emptyRows(2);
  setVertex(m, 0, kLeftHand, 1.f, 0.f);
  setVertex(m, 1, kLeftHand, 5.f, 0.f);
  // N = 2, B = 3: bins [0, 1), [0, 1), [1, 2).
  const Eigen::VectorXd s = rec::poseSummary(m, {3, {VertexKind::LeftHand}});
  ASSERT_EQ(s.size(), 6);
  EXPECT_DOUBLE_EQ(s[0], 1);
  EXPECT_DOUBLE_EQ(s[2], 1);
  EXPECT_DOUBLE_EQ(s[4], 5);
}

TEST(PoseSummary, RefusesAnEmptyOrNarrowMatrix) {
  EXPECT_THROW(rec::poseSummary(cv::Mat(), {1, {VertexKind::Head}}), rec::InputError);
  EXPECT_THROW(rec::poseSummary(cv::Mat::zeros(3, 5, CV_32F), {1, {VertexKind::Head}}), rec::InputError);
}

TEST(PoseSummary, NamesAreTheVertexKindNames) {
  VertexKind k = VertexKind::Head;
  EXPECT_TRUE(rec::bodyVertexKind("right_elbow", &k));
  EXPECT_EQ(k, VertexKind::RightElbow);
  EXPECT_FALSE(rec::bodyVertexKind("detail", &k));
  EXPECT_FALSE(rec::bodyVertexKind("left_foot", &k));
}

TEST_F(PoseSummaryModel, TheSummaryDecidesWhereTheDetectorsCannot) {
  const rec::Recogniser r(rec::AffinityParams{}, rec::loadDetectorBank(write("d.yaml", kBank)),
                          rec::loadClassifier(write("c.yaml", kClassifier)), 2);
  ASSERT_EQ(r.classifier().pose_summary.size(), 2);
  auto seq = rec::syntheticGesture("hit", 10);
  const int lh = seq[0].find(VertexKind::LeftHand);
  ASSERT_GE(lh, 0);
  for (auto& g : seq) g.vertices[g.find(VertexKind::LeftHand)].x = -1.5f;
  const rec::Classification left = r.classify(seq);
  for (auto& g : seq) g.vertices[g.find(VertexKind::LeftHand)].x = 1.5f;
  const rec::Classification right = r.classify(seq);
  EXPECT_EQ(left.label, "left");
  EXPECT_EQ(right.label, "right");
  ASSERT_EQ(right.pose_summary.size(), 2);
  EXPECT_FLOAT_EQ(static_cast<float>(right.pose_summary[0]), 1.5f);
  // Mirrored x leaves every distance between frames unchanged, so the detectors see the same thing.
  EXPECT_NEAR(left.detector_outputs[0], right.detector_outputs[0], 1e-9);
}

TEST_F(PoseSummaryModel, AMatrixAloneIsRefusedWhenTheModelNeedsTheSequence) {
  const rec::Recogniser r(rec::AffinityParams{}, rec::loadDetectorBank(write("d.yaml", kBank)),
                          rec::loadClassifier(write("c.yaml", kClassifier)), 2);
  const cv::Mat a = (cv::Mat_<float>(2, 2) << 1.f, 0.5f, 0.5f, 1.f);
  try {
    r.classifyMatrix(a);
    ADD_FAILURE() << "no InputError";
  } catch (const rec::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pose summary"), std::string::npos) << e.what();
  }
  cv::Mat encoded = emptyRows(2);
  setVertex(encoded, 0, kLeftHand, -1.f, 0.f);
  setVertex(encoded, 1, kLeftHand, -1.f, 0.f);
  EXPECT_EQ(r.classifyMatrix(a, encoded).label, "left");
}

TEST_F(PoseSummaryModel, BadFieldsAndMismatchedInputsAreNamed) {
  const auto bank = rec::loadDetectorBank(write("d.yaml", kBank));
  auto expectError = [&](const std::string& text, const std::string& part, bool at_load) {
    try {
      const auto c = rec::loadClassifier(write("bad.yaml", text));
      if (at_load) ADD_FAILURE() << "loaded: " << part;
      rec::checkModel(bank, c);
      ADD_FAILURE() << "no ModelError: " << part;
    } catch (const rec::ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  std::string t = kClassifier;
  const std::string vertices = "vertices: [left_hand]";
  expectError(std::string(t).replace(t.find(vertices), vertices.size(), "vertices: [left_foot]"),
              "pose_summary.vertices[0]", true);
  const std::string bins = "time_bins: 1";
  expectError(std::string(t).replace(t.find(bins), bins.size(), "time_bins: -1"), "pose_summary.time_bins", true);
  // Two bins make four summary values: with one detector the classifier would need 5 inputs, not 3.
  const std::string two = std::string(t).replace(t.find(bins), bins.size(), "time_bins: 2");
  expectError(two, "pose_summary", true);
  const std::string summary = "pose_summary: {time_bins: 1, vertices: [left_hand]}";
  const std::string spread = std::string(t).replace(t.find(summary), summary.size(),
                                                    "pose_summary: {time_bins: 1, vertices: [left_hand], spread: yes}");
  expectError(spread, "pose_summary.spread", true);
  // With spread the one-bin summary has 4 values: the 3 inputs leave no room for the detector.
  const std::string with_spread = std::string(t).replace(
      t.find(summary), summary.size(), "pose_summary: {time_bins: 1, vertices: [left_hand], spread: true}");
  expectError(with_spread, "pose_summary", true);
  const std::string line = "pose_summary: {time_bins: 1, vertices: [left_hand]}\n";
  const std::string no_summary = std::string(t).replace(t.find(line), line.size(), "");
  expectError(no_summary, "inputs", false);
}
