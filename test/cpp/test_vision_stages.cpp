// gtests of every perception stage on synthetic images: a drawn robot-like figure with known limbs, hand
// positions and angles (src/vision/synthetic_figure.cpp).
#include "vision_test_util.h"

#include "gesture_learning/vision/perception.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

using namespace gesture_learning::vision;
using namespace gesture_learning::vision::testing;
using gesture_learning::common::FeatureGraph;
using gesture_learning::common::VertexKind;

namespace {

constexpr double kFps = 30.0;

// Idle for `idle_s`, then the pose `target` reached over `move_s` and held; returns the last result.
PerceptionResult raiseAndHold(TruthPipeline& p, const SyntheticScene& scene, const FigurePose& rest,
                              const FigurePose& target, FigureTruth* truth, double idle_s = 1.2,
                              double move_s = 0.5, double hold_s = 0.2) {
  std::uint32_t seq = 0;
  PerceptionResult r;
  const int idle = static_cast<int>(idle_s * kFps), move = static_cast<int>(move_s * kFps),
            hold = static_cast<int>(hold_s * kFps);
  for (int i = 0; i < idle + move + hold; ++i) {
    FigurePose pose = rest;
    const double a = std::clamp((i - idle) / static_cast<double>(move), 0.0, 1.0);
    for (int k = 0; k < 2; ++k) {
      pose.arms[k].shoulder_angle = rest.arms[k].shoulder_angle + a * (target.arms[k].shoulder_angle - rest.arms[k].shoulder_angle);
      pose.arms[k].elbow_bend = rest.arms[k].elbow_bend + a * (target.arms[k].elbow_bend - rest.arms[k].elbow_bend);
      pose.arms[k].fingers = target.arms[k].fingers;
    }
    r = p.step(scene, pose, seq / kFps, seq, truth);
    ++seq;
  }
  return r;
}

// GL_DEBUG_DIR=/tmp/x writes the debug view of a test's last frame there (for looking, not for asserting).
void dumpDebug(const PerceptionResult& r, const std::string& name) {
  if (const char* dir = std::getenv("GL_DEBUG_DIR")) cv::imwrite(std::string(dir) + "/" + name + ".png", drawDebug(r));
}

}  // namespace

TEST(SyntheticFigure, TruthFollowsTheAngles) {
  FigurePose pose = restPose(160, 140, 30);
  pose.arms[0].shoulder_angle = 0.0;  // figure's left arm straight out to the observer's right
  pose.arms[0].elbow_bend = M_PI / 2; // forearm straight up
  const FigureTruth t = SyntheticScene::truthOf(pose);
  EXPECT_NEAR(t.elbow[0].x - t.shoulder[0].x, FigureProportions::kUpperArm * 30, 1e-9);
  EXPECT_NEAR(t.elbow[0].y, t.shoulder[0].y, 1e-9);
  EXPECT_NEAR(t.hand[0].x, t.elbow[0].x, 1e-9);
  EXPECT_NEAR(t.elbow[0].y - t.hand[0].y, FigureProportions::kForearm * 30, 1e-9);  // up = smaller image y
  EXPECT_GT(t.shoulder[0].x, t.shoulder[1].x);  // the figure's left is on the image's right
}

TEST(Motion, StillSceneHasNoForegroundAndAMovedArmHas) {
  SyntheticScene scene;
  MotionExtractor m(MotionOptions{});
  const FigurePose rest = restPose(160, 140, 30);
  for (int i = 0; i < 45; ++i) m.apply(scene.render(rest, i), i / kFps);
  EXPECT_FALSE(m.warmingUp());
  EXPECT_EQ(cv::countNonZero(m.foreground()), 0) << "sensor noise or the still figure counted as motion";
  FigurePose raised = rest;
  raised.arms[0].shoulder_angle = 0.0;
  FigureTruth t;
  const cv::Mat& fg = m.apply(scene.render(raised, 45, &t), 45 / kFps);
  const cv::Point2d mid = (t.elbow[0] + t.hand[0]) * 0.5;  // middle of the raised forearm
  EXPECT_EQ(fg.at<uchar>(cv::Point(mid)), 255);
  EXPECT_GT(cv::countNonZero(fg), 0.5 * FigureProportions::kArmThickness * 30 * 2.1 * 30);
}

TEST(Motion, AFrozenBackgroundKeepsTheObserverSeeingThroughItsOwnMotion) {
  // The observer's own arm sweeps through most of its view (more than camera_motion_fraction) and leaves again.
  // Learning: the background restarts when the arm comes and again when it goes (ego-motion rule), so the
  // observer is blind (warming up) just when the other robot starts to react. Frozen (the observer knows it is
  // moving): no restart, and the view is clean and usable the moment the arm has gone.
  SyntheticScene scene;
  const FigurePose rest = restPose(160, 140, 30);
  for (bool frozen : {false, true}) {
    MotionExtractor m(MotionOptions{});
    int i = 0;
    for (; i < 45; ++i) m.apply(scene.render(rest, i), i / kFps);
    for (; i < 75; ++i) {  // 1 s with the observer's arm over 60 % of the image
      cv::Mat frame = scene.render(rest, i);
      cv::rectangle(frame, cv::Rect(0, 0, frame.cols, frame.rows * 6 / 10), cv::Scalar(40, 40, 160), cv::FILLED);
      m.apply(frame, i / kFps, frozen);
    }
    for (; i < 80; ++i) m.apply(scene.render(rest, i), i / kFps);  // the arm has gone
    const int left = cv::countNonZero(m.foreground());
    EXPECT_EQ(left, 0) << (frozen ? "frozen" : "learning");
    if (frozen) {
      EXPECT_EQ(m.cameraMotions(), 0);
      EXPECT_FALSE(m.warmingUp()) << "a frozen background must stay usable";
    } else {
      EXPECT_EQ(m.cameraMotions(), 2);
      EXPECT_TRUE(m.warmingUp()) << "expected the learning model to be blind after the restart";
    }
  }
}

TEST(Perception, OwnMotionComesFromTheObserversOwnPrimitivesOnly) {
  PerceptionOptions o;
  o.detector.type = "haar";
  o.motion.own_robot = "demonstrator";
  Perception p(o);
  p.addPrimitiveEvent("learner", "block", true, 1.0);   // the other robot: not own motion
  p.addPrimitiveEvent("demonstrator", "hit", true, 2.0);
  EXPECT_FALSE(p.ownMotionAt(1.5));
  EXPECT_TRUE(p.ownMotionAt(2.5));                        // open until its end arrives
  p.addPrimitiveEvent("learner", "block", false, 3.0);
  p.addPrimitiveEvent("demonstrator", "hit", false, 4.0);
  EXPECT_TRUE(p.ownMotionAt(3.9));
  EXPECT_FALSE(p.ownMotionAt(4.1));
}

struct LimbCase {
  double shoulder_angle, elbow_bend, head;
};

class LimbsAtKnownAngles : public ::testing::TestWithParam<LimbCase> {};

TEST_P(LimbsAtKnownAngles, HandElbowAndAngleMatchTheDrawing) {
  const LimbCase c = GetParam();
  SyntheticScene scene;
  TruthPipeline p;
  const FigurePose rest = restPose(160, 150, c.head);
  FigurePose target = rest;
  target.arms[0].shoulder_angle = c.shoulder_angle;
  target.arms[0].elbow_bend = c.elbow_bend;
  FigureTruth t;
  const PerceptionResult r = raiseAndHold(p, scene, rest, target, &t);
  ASSERT_TRUE(r.ok) << r.error;
  dumpDebug(r, "limb_" + std::to_string(static_cast<int>(c.shoulder_angle * 10)) + "_" +
                   std::to_string(static_cast<int>(c.elbow_bend * 10)));
  const Limb& left = r.limbs[0];
  ASSERT_TRUE(left.found);
  const double h = c.head;
  EXPECT_LT(dist(left.hand, handTip(t, 0)), 0.35 * h) << "hand " << left.hand << " truth " << handTip(t, 0);
  EXPECT_GT(left.hand_confidence, 0.5);
  if (std::abs(c.elbow_bend) > 0.6) {
    EXPECT_TRUE(left.elbow_from_defect);
    EXPECT_LT(dist(left.elbow, t.elbow[0]), 0.45 * h) << "elbow " << left.elbow << " truth " << t.elbow[0];
  }
  EXPECT_FALSE(r.limbs[1].found) << "the still right arm is not a moving limb";
  // The graph's shoulder->hand direction equals the drawn one (y up).
  const FeatureGraph& g = r.graph;
  const int sh = g.find(VertexKind::LeftShoulder), hand = g.find(VertexKind::LeftHand);
  ASSERT_GE(sh, 0);
  ASSERT_GE(hand, 0);
  EXPECT_GE(g.find(VertexKind::RightShoulder), 0) << "shoulders belong to the torso, limb or not";
  EXPECT_LT(g.find(VertexKind::RightHand), 0) << "no moving right limb, no right hand";
  const double measured = std::atan2(g.vertices[hand].y - g.vertices[sh].y, g.vertices[hand].x - g.vertices[sh].x);
  const cv::Point2d d = handTip(t, 0) - t.shoulder[0];
  const double truth_angle = std::atan2(-d.y, d.x);
  EXPECT_NEAR(std::remainder(measured - truth_angle, 2 * M_PI), 0.0, 10 * M_PI / 180);
}

INSTANTIATE_TEST_SUITE_P(Synthetic, LimbsAtKnownAngles,
                         ::testing::Values(LimbCase{0.0, 0.0, 30}, LimbCase{0.6, 0.0, 30}, LimbCase{0.0, 1.2, 30},
                                           LimbCase{1.1, 0.8, 24}, LimbCase{-0.3, 1.4, 36}, LimbCase{0.3, -1.0, 30}));

TEST(Limbs, FingersBecomeDetailsNearTheHand) {
  SyntheticScene scene;
  TruthPipeline p;
  const FigurePose rest = restPose(110, 150, 44);
  FigurePose target = rest;
  target.arms[0].shoulder_angle = 0.2;
  target.arms[0].elbow_bend = 0.0;
  target.arms[0].fingers = true;
  FigureTruth t;
  const PerceptionResult r = raiseAndHold(p, scene, rest, target, &t);
  dumpDebug(r, "fingers");
  const Limb& l = r.limbs[0];
  ASSERT_TRUE(l.found);
  ASSERT_GE(l.details.size(), 2u);
  int near_tip = 0;
  for (const auto& d : l.details)
    for (const auto& tip : t.finger_tips[0])
      if (dist(d, tip) < 0.2 * 44) {
        ++near_tip;
        break;
      }
  EXPECT_GE(near_tip, 2);
  EXPECT_GE(r.graph.find(VertexKind::Detail), 0);
  EXPECT_EQ(r.graph.vertices[r.graph.find(VertexKind::Detail)].parent, r.graph.find(VertexKind::LeftHand));
}
