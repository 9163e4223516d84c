// The affinity matrix: properties the method promises (symmetry, constant diagonal, determinism, sensitivity to
// time order, a threshold that rejects) and hand-computed distances, resizing and normalisation.
#include "gesture_learning/recognition/affinity.h"
#include "gesture_learning/recognition/synthetic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rec = gesture_learning::recognition;
using gesture_learning::common::FeatureGraph;
using gesture_learning::common::VertexKind;

namespace {

constexpr double kPi = 3.14159265358979323846;

double maxAbsDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

FeatureGraph headTorso(float hx, float hy, bool torso_to_head) {
  FeatureGraph g;
  g.vertices.push_back({VertexKind::Head, hx, hy, 1.f, -1});
  g.vertices.push_back({VertexKind::Torso, 0.f, 0.f, 1.f, -1});
  const double len = std::hypot(hx, hy);
  if (torso_to_head) g.edges.push_back({1, 0, static_cast<float>(len), static_cast<float>(std::atan2(hy, hx))});
  else g.edges.push_back({0, 1, static_cast<float>(len), static_cast<float>(std::atan2(-hy, -hx))});
  return g;
}

}  // namespace

TEST(Affinity, SelfMatrixIsSymmetricWithConstantDiagonal) {
  const auto seq = rec::syntheticGesture("hit", 40, 0.03, 7);
  const cv::Mat m = rec::affinityMatrix(seq, rec::AffinityParams{});
  ASSERT_EQ(m.rows, 40);
  ASSERT_EQ(m.cols, 40);
  ASSERT_EQ(m.type(), CV_32F);
  EXPECT_EQ(maxAbsDiff(m, m.t()), 0.0);
  for (int i = 0; i < m.rows; ++i) EXPECT_FLOAT_EQ(m.at<float>(i, i), 1.f) << "diagonal at " << i;
  // Not trivially constant: the gesture moves, so some off-diagonal pairs are much less similar.
  double lo = 0, hi = 0;
  cv::minMaxLoc(m, &lo, &hi);
  EXPECT_LT(lo, 0.5);
}

TEST(Affinity, IdenticalGesturesGiveIdenticalMatrices) {
  const auto a = rec::syntheticGesture("hug", 35, 0.02, 3);
  const auto b = rec::syntheticGesture("hug", 35, 0.02, 3);  // generated again, not copied
  const cv::Mat ma = rec::affinityMatrix(a, rec::AffinityParams{});
  const cv::Mat mb = rec::affinityMatrix(b, rec::AffinityParams{});
  EXPECT_EQ(maxAbsDiff(ma, mb), 0.0);
  // A different gesture of the same length gives a different matrix (the test can fail).
  const cv::Mat mc = rec::affinityMatrix(rec::syntheticGesture("hit", 35, 0.02, 3), rec::AffinityParams{});
  EXPECT_GT(maxAbsDiff(ma, mc), 0.1);
}

TEST(Affinity, TimeReversedGestureDiffers) {
  const auto seq = rec::syntheticGesture("hit", 30, 0.0, 1);
  auto rev = seq;
  std::reverse(rev.begin(), rev.end());
  const cv::Mat m = rec::affinityMatrix(seq, rec::AffinityParams{});
  const cv::Mat r = rec::affinityMatrix(rev, rec::AffinityParams{});
  EXPECT_GT(maxAbsDiff(m, r), 0.1) << "the affinity matrix must see the order of time";
  // ... and reversing time is exactly a flip of both axes.
  cv::Mat flipped;
  cv::flip(m, flipped, -1);
  EXPECT_EQ(maxAbsDiff(r, flipped), 0.0);
}

TEST(Affinity, ThresholdRejectsDissimilarPairs) {
  rec::AffinityParams p;
  EXPECT_GT(rec::similarity(p.threshold, p), 0.0);
  EXPECT_EQ(rec::similarity(p.threshold + 1e-9, p), 0.0);
  EXPECT_DOUBLE_EQ(rec::similarity(0.0, p), 1.0);
  EXPECT_NEAR(rec::similarity(0.1, p), std::exp(-0.1 / p.sigma), 1e-12);
  // Arms down vs right arm up and forward: dissimilar, rejected.
  const FeatureGraph down = rec::syntheticFrame(-kPi / 2, -kPi / 2, -kPi / 2, -kPi / 2, 0);
  const FeatureGraph up = rec::syntheticFrame(-kPi / 2, -kPi / 2, 1.0, 1.2, 0);
  const FeatureGraph nearly = rec::syntheticFrame(-kPi / 2, -kPi / 2, -kPi / 2 + 0.1, -kPi / 2 + 0.1, 0);
  const double d_far = rec::frameDistance(down, up, p), d_near = rec::frameDistance(down, nearly, p);
  EXPECT_GT(d_far, p.threshold);
  EXPECT_EQ(rec::similarity(d_far, p), 0.0);
  EXPECT_LT(d_near, p.threshold);
  EXPECT_GT(rec::similarity(d_near, p), 0.5);
  // In the matrix of a hit the rest frame and the raised frames are rejected: exact zeros appear.
  const cv::Mat m = rec::affinityMatrix(rec::syntheticGesture("hit", 30), p);
  EXPECT_EQ(m.at<float>(0, 29), 0.f);
  EXPECT_GT(cv::countNonZero(m == 0), 0);
  // With a threshold above every distance nothing is rejected (the zeros came from the threshold).
  p.threshold = 1e9;
  EXPECT_EQ(cv::countNonZero(rec::affinityMatrix(rec::syntheticGesture("hit", 30), p) == 0), 0);
}

TEST(Affinity, DistanceMatchesHandComputedExample) {
  rec::AffinityParams p;  // position 1, length 1, angle 0.5, missing 1
  // a: head (0, 1) above the torso, edge head -> torso. b: head moved 0.3 right, edge stored torso -> head.
  const FeatureGraph a = headTorso(0.f, 1.f, false);
  const FeatureGraph b = headTorso(0.3f, 1.f, true);
  // Terms: head 0.3; torso 0; edge (head, torso): |1 - sqrt(1.09)| + 0.5 * angle between "down" and the
  // direction from the 0.3-shifted head to the torso. Mean over 3 terms.
  const double len_b = std::sqrt(0.09 + 1.0);
  const double ang_a = -kPi / 2, ang_b = std::atan2(-1.0, -0.3);
  const double expected = (0.3 + 0.0 + (len_b - 1.0) + 0.5 * std::fabs(ang_a - ang_b)) / 3.0;
  EXPECT_NEAR(rec::frameDistance(a, b, p), expected, 1e-6);
  EXPECT_NEAR(rec::frameDistance(b, a, p), expected, 1e-6);
  // A vertex kind seen in one frame only costs missing_vertex_cost: a has head + torso + edge, c only the head.
  FeatureGraph c;
  c.vertices.push_back({VertexKind::Head, 0.f, 1.f, 1.f, -1});
  EXPECT_NEAR(rec::frameDistance(a, c, p), (0.0 + 1.0 + 1.0) / 3.0, 1e-9);
  // Two empty frames (subject not found) are identical.
  EXPECT_EQ(rec::frameDistance(FeatureGraph{}, FeatureGraph{}, p), 0.0);
}

TEST(Affinity, DetailVerticesAreMatchedNotIndexed) {
  rec::AffinityParams p;
  FeatureGraph a;
  a.vertices.push_back({VertexKind::LeftHand, 1.f, 1.f, 1.f, -1});
  a.vertices.push_back({VertexKind::Detail, 1.1f, 1.f, 0.9f, 0});
  a.vertices.push_back({VertexKind::Detail, 1.f, 1.2f, 0.8f, 0});
  FeatureGraph b = a;
  std::swap(b.vertices[1], b.vertices[2]);  // same details, other order
  EXPECT_NEAR(rec::frameDistance(a, b, p), 0.0, 1e-12);
  // Details are relative to their hand: moving the whole hand costs the hand's displacement only.
  FeatureGraph moved = a;
  for (auto& v : moved.vertices) v.x += 0.5f;
  EXPECT_NEAR(rec::frameDistance(a, moved, p), 0.5 / (1.0 + 2 * p.detail_weight), 1e-6);
  // One detail fewer: that detail is unmatched (missing cost, weighted).
  FeatureGraph fewer = a;
  fewer.vertices.pop_back();
  const double expected = (0.0 + p.detail_weight * p.missing_vertex_cost) / (1.0 + 2 * p.detail_weight);
  EXPECT_NEAR(rec::frameDistance(a, fewer, p), expected, 1e-9);
  EXPECT_NEAR(rec::frameDistance(fewer, a, p), expected, 1e-9);
}

TEST(Affinity, BadInputIsAClearError) {
  EXPECT_THROW(
      {
        try {
          rec::affinityMatrix({}, rec::AffinityParams{});
        } catch (const rec::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
          throw;
        }
      },
      rec::InputError);
  auto seq = rec::syntheticGesture("hug", 5);
  seq[2].vertices[6].x = std::numeric_limits<float>::quiet_NaN();
  try {
    rec::affinityMatrix(seq, rec::AffinityParams{});
    FAIL() << "NaN accepted";
  } catch (const rec::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("frame 2"), std::string::npos) << m;
    EXPECT_NE(m.find("vertex 6"), std::string::npos) << m;
    EXPECT_NE(m.find("x is nan"), std::string::npos) << m;
  }
  auto bad_edge = rec::syntheticGesture("hug", 3);
  bad_edge[1].edges[0].target = 99;
  EXPECT_THROW(rec::affinityMatrix(bad_edge, rec::AffinityParams{}), rec::InputError);
  // A single frame is a valid 1 x 1 matrix (the recogniser refuses it, see test_recognition_model).
  const cv::Mat one = rec::affinityMatrix(rec::syntheticGesture("hit", 1), rec::AffinityParams{});
  ASSERT_EQ(one.rows, 1);
  EXPECT_FLOAT_EQ(one.at<float>(0, 0), 1.f);
}

TEST(Preprocess, ResizeIsInterAreaAndMinMaxAsComputedByHand) {
  rec::Preprocessing pre;
  // 4 x 4 -> 2 x 2: INTER_AREA with an integer factor = mean of each 2 x 2 block.
  cv::Mat m(4, 4, CV_32F);
  for (int i = 0; i < 16; ++i) m.at<float>(i / 4, i % 4) = static_cast<float>(i + 1);
  pre.normalisation = rec::Normalisation::None;
  cv::Mat r = rec::preprocess(m, 2, pre);
  EXPECT_FLOAT_EQ(r.at<float>(0, 0), 3.5f);
  EXPECT_FLOAT_EQ(r.at<float>(0, 1), 5.5f);
  EXPECT_FLOAT_EQ(r.at<float>(1, 0), 11.5f);
  EXPECT_FLOAT_EQ(r.at<float>(1, 1), 13.5f);
  pre.normalisation = rec::Normalisation::MinMax;
  r = rec::preprocess(m, 2, pre);
  EXPECT_FLOAT_EQ(r.at<float>(0, 0), 0.f);
  EXPECT_FLOAT_EQ(r.at<float>(0, 1), 0.2f);
  EXPECT_FLOAT_EQ(r.at<float>(1, 0), 0.8f);
  EXPECT_FLOAT_EQ(r.at<float>(1, 1), 1.f);
  // 3 x 3 -> 2 x 2: each output cell covers 1.5 input cells per axis (weights 1, 0.5 / 0.5, 1).
  cv::Mat t(3, 3, CV_32F);
  for (int i = 0; i < 9; ++i) t.at<float>(i / 3, i % 3) = static_cast<float>(i);
  pre.normalisation = rec::Normalisation::None;
  r = rec::preprocess(t, 2, pre);
  EXPECT_NEAR(r.at<float>(0, 0), 3.0 / 2.25, 1e-5);
  EXPECT_NEAR(r.at<float>(0, 1), 6.0 / 2.25, 1e-5);
  EXPECT_NEAR(r.at<float>(1, 0), 12.0 / 2.25, 1e-5);
  EXPECT_NEAR(r.at<float>(1, 1), 15.0 / 2.25, 1e-5);
  pre.normalisation = rec::Normalisation::MinMax;
  r = rec::preprocess(t, 2, pre);
  EXPECT_NEAR(r.at<float>(0, 1), 0.25, 1e-6);
  EXPECT_NEAR(r.at<float>(1, 0), 0.75, 1e-6);
  // N == S: no resize, normalisation only; a constant matrix becomes zeros.
  r = rec::preprocess(m, 4, pre);
  EXPECT_FLOAT_EQ(r.at<float>(0, 0), 0.f);
  EXPECT_FLOAT_EQ(r.at<float>(3, 3), 1.f);
  EXPECT_NEAR(r.at<float>(1, 2), (7.0 - 1.0) / 15.0, 1e-6);
  r = rec::preprocess(cv::Mat(5, 5, CV_32F, cv::Scalar(0.7)), 3, pre);
  EXPECT_EQ(cv::countNonZero(r), 0);
  EXPECT_THROW(rec::preprocess(cv::Mat(3, 4, CV_32F, cv::Scalar(1)), 2, pre), rec::InputError);
  EXPECT_THROW(rec::preprocess(cv::Mat(), 2, pre), rec::InputError);
}
