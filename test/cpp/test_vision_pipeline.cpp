// gtests of the feature graph, segmentation, feedback light, subject detection and the whole pipeline on
// synthetic images with known ground truth.
#include "vision_test_util.h"

#include "gesture_learning/vision/perception.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

using namespace gesture_learning::vision;
using namespace gesture_learning::vision::testing;
using gesture_learning::common::FeatureGraph;
using gesture_learning::common::VertexKind;

namespace {

constexpr double kFps = 30.0;

struct Shown {
  int kind;
  double start, end;  // seconds
};

// Renders a sequence: idle, then the gestures at their times, idle in between; calls f(frame, pose, stamp).
template <class F>
void playSequence(const FigurePose& rest, const std::vector<Shown>& gestures, double total_s, F&& f) {
  for (int i = 0; i < static_cast<int>(total_s * kFps); ++i) {
    const double t = i / kFps;
    FigurePose pose = rest;
    for (const Shown& g : gestures)
      if (t >= g.start && t <= g.end) pose = gesturePose(rest, g.kind, (t - g.start) / (g.end - g.start));
    f(i, pose, t);
  }
}

PerceptionResult holdPose(TruthPipeline& p, const SyntheticScene& scene, const FigurePose& rest,
                          const FigurePose& target) {
  PerceptionResult r;
  for (int i = 0; i < 36; ++i) r = p.step(scene, i < 30 ? rest : target, i / kFps, i);
  return r;
}

const gesture_learning::common::FeatureVertex* vertex(const FeatureGraph& g, VertexKind k) {
  const int i = g.find(k);
  return i < 0 ? nullptr : &g.vertices[i];
}

}  // namespace

TEST(FeatureGraph, SameGestureAtTwoDistancesGivesTheSameGraph) {
  SyntheticScene scene;
  std::vector<FeatureGraph> graphs;
  for (double head : {22.0, 38.0}) {
    TruthPipeline p;
    const FigurePose rest = restPose(150, 150, head);
    FigurePose target = gesturePose(rest, 1, 0.5);  // hug: both arms spread
    graphs.push_back(holdPose(p, scene, rest, target).graph);
  }
  for (VertexKind k : {VertexKind::Head, VertexKind::LeftHand, VertexKind::RightHand, VertexKind::LeftShoulder}) {
    const auto* a = vertex(graphs[0], k);
    const auto* b = vertex(graphs[1], k);
    ASSERT_TRUE(a && b) << gesture_learning::common::vertexKindName(k);
    EXPECT_NEAR(a->x, b->x, 0.3) << gesture_learning::common::vertexKindName(k);
    EXPECT_NEAR(a->y, b->y, 0.3) << gesture_learning::common::vertexKindName(k);
  }
  // Subject frame: the head is above the torso (y up), unit = head height (head-torso distance about 1.65).
  const auto* head = vertex(graphs[1], VertexKind::Head);
  EXPECT_GT(head->y, 1.3);
  EXPECT_LT(head->y, 2.0);
  EXPECT_NEAR(graphs[1].head_size_px, 38.0, 3.0);
  // The figure's own left hand is on the observer's right (x > 0).
  EXPECT_GT(vertex(graphs[1], VertexKind::LeftHand)->x, 0.5);
  EXPECT_LT(vertex(graphs[1], VertexKind::RightHand)->x, -0.5);
  // Edges carry length and angle consistent with their vertices.
  for (const auto& e : graphs[1].edges) {
    const auto& s = graphs[1].vertices[e.source];
    const auto& t = graphs[1].vertices[e.target];
    EXPECT_NEAR(e.length, std::hypot(t.x - s.x, t.y - s.y), 1e-4);
    EXPECT_NEAR(e.angle, std::atan2(t.y - s.y, t.x - s.x), 1e-4);
  }
}

TEST(FeatureGraph, HandIdentityIsStableAndDisplacementFollowsTheBody) {
  SyntheticScene scene;
  TruthPipeline p;
  const FigurePose rest = restPose(120, 150, 28);
  std::uint32_t seq = 0;
  // Both arms up, then the figure steps 1.5 head heights to the observer's right while keeping the pose.
  FigurePose up = gesturePose(rest, 1, 0.5);
  int left_right_ok = 0, frames_with_both = 0;
  PerceptionResult r;
  for (int i = 0; i < 75; ++i, ++seq) {
    FigurePose pose = i < 35 ? rest : up;
    if (i >= 45) pose.torso_cx = rest.torso_cx + std::min(1.0, (i - 45) / 20.0) * 1.5 * 28;
    r = p.step(scene, pose, seq / kFps, seq);
    const auto* l = vertex(r.graph, VertexKind::LeftHand);
    const auto* rr = vertex(r.graph, VertexKind::RightHand);
    if (i >= 36 && l && rr) {
      ++frames_with_both;
      left_right_ok += l->x > rr->x;
    }
  }
  EXPECT_GE(frames_with_both, 30);
  EXPECT_EQ(left_right_ok, frames_with_both);
  ASSERT_TRUE(r.in_gesture);
  EXPECT_NEAR(r.graph.displacement_x, 1.5, 0.2);
  EXPECT_NEAR(r.graph.displacement_y, 0.0, 0.2);
  // The torso vertex moved with the body in the gesture's frame.
  EXPECT_NEAR(vertex(r.graph, VertexKind::Torso)->x, 1.5, 0.2);
}

TEST(Segmenter, HysteresisAndMinimumDurations) {
  SegmenterOptions o;
  o.start_threshold = 0.1;
  o.stop_threshold = 0.05;
  o.min_gesture_s = 0.3;
  o.min_pause_s = 0.4;
  o.energy_window_s = 0.0;  // raw energies: this test is about the hysteresis itself
  MotionSegmenter s(o);
  std::vector<SegmentEvent> events;
  auto energy = [](double t) {
    if (t >= 1.0 && t < 1.15) return 0.5;   // a twitch: shorter than min_gesture_s
    if (t >= 2.0 && t < 4.0) return (t > 2.9 && t < 3.1) ? 0.07 : 0.3;  // a dip above stop: one gesture
    if (t >= 5.0 && t < 6.0) return 0.3;
    return 0.0;
  };
  for (int i = 0; i < 8 * 30; ++i)
    if (auto e = s.update(i / 30.0, energy(i / 30.0))) events.push_back(*e);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].phase, SegmentEvent::Phase::Started);
  EXPECT_NEAR(events[0].start, 2.0, 0.04);
  EXPECT_EQ(events[1].phase, SegmentEvent::Phase::Ended);
  EXPECT_NEAR(events[1].end, 4.0, 0.05);
  EXPECT_EQ(events[0].id, events[1].id);
  EXPECT_NEAR(events[1].frames, 60, 2);
  EXPECT_NEAR(events[2].start, 5.0, 0.04);
  EXPECT_NEAR(events[3].end, 6.0, 0.05);
  EXPECT_EQ(events[3].id, 2u);
}

TEST(Segmenter, TheWindowEndsAGestureDespiteFlicker) {
  // After the gesture the view flickers (camera jitter, a trembling robot): single frames above the low threshold.
  auto energy = [](int i) { return i >= 30 && i < 90 ? 0.1 : (i % 4 == 0 ? 0.03 : 0.0); };
  for (const char* statistic : {"mean", "median"}) {
    for (double window : {0.0, 0.3}) {
      SegmenterOptions o;
      o.energy_window_s = window;
      o.energy_statistic = statistic;
      o.min_pause_s = 0.5;  // the mean needs the long pause: its level sinks below the low threshold only slowly
      o.stop_threshold = 0.012;  // the flicker's mean is 0.0075: below this threshold, near the default 0.010
      MotionSegmenter s(o);
      int ended = 0;
      double end = 0;
      for (int i = 0; i < 200; ++i)
        if (auto e = s.update(i / 30.0, energy(i)); e && e->phase == SegmentEvent::Phase::Ended) ++ended, end = e->end;
      if (window == 0.0) {
        EXPECT_EQ(ended, 0) << statistic << ": without a window the flicker keeps the gesture open";
      } else {
        EXPECT_EQ(ended, 1) << statistic;
        EXPECT_NEAR(end, 3.0, 0.3) << statistic;  // the window lags an abrupt stop by up to its length
      }
    }
  }
}

TEST(Segmenter, TheMedianIgnoresFlickerBurstsThatTheMeanCounts) {
  // Two-frame bursts in every six frames after the gesture, as camera jitter gives at 1.5 m: the window's mean
  // stays at 0.017, above the low threshold, so the mean keeps the gesture open; the median is 0.
  auto energy = [](int i) { return i >= 30 && i < 90 ? 0.1 : (i % 6 < 2 ? 0.05 : 0.0); };
  for (const char* statistic : {"mean", "median"}) {
    SegmenterOptions o;
    o.energy_statistic = statistic;
    MotionSegmenter s(o);
    std::vector<SegmentEvent> ended;
    for (int i = 0; i < 200; ++i)
      if (auto e = s.update(i / 30.0, energy(i)); e && e->phase == SegmentEvent::Phase::Ended) ended.push_back(*e);
    if (std::string(statistic) == "mean") {
      EXPECT_TRUE(ended.empty()) << "the mean counts the bursts";
    } else {
      ASSERT_EQ(ended.size(), 1u);
      EXPECT_NEAR(ended[0].start, 1.0, 0.1);
      EXPECT_NEAR(ended[0].end, 3.0, 0.3);  // the window's lag (half of it) plus a burst
      // decided soon after the motion stopped: the reaction of a robot waiting for the segment can start at once
      EXPECT_LT(ended[0].stamp - 3.0, 0.35);
    }
  }
}

TEST(Segmenter, APoseHeldMidGestureDoesNotEndIt) {
  // Background subtraction keeps a held, raised arm foreground: the energy dips while it is held, but stays above
  // the low threshold, so the short pause of the defaults does not split the gesture.
  auto energy = [](double t) {
    if (t >= 1.0 && t < 1.5) return 0.08;  // raising
    if (t >= 1.5 && t < 2.3) return 0.04;  // held
    if (t >= 2.3 && t < 2.8) return 0.08;  // lowering back to rest
    return 0.0;
  };
  MotionSegmenter s{SegmenterOptions{}};
  std::vector<SegmentEvent> ended;
  for (int i = 0; i < 4 * 30; ++i)
    if (auto e = s.update(i / 30.0, energy(i / 30.0)); e && e->phase == SegmentEvent::Phase::Ended) ended.push_back(*e);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_NEAR(ended[0].end, 2.8, 0.2);
}

TEST(Segmenter, OracleFollowsGroundTruthEventsOfItsRobot) {
  OracleSegmenter s("demonstrator");
  s.addEvent("learner", "block", true, 0.5);
  s.addEvent("demonstrator", "hit", true, 1.0);
  s.addEvent("demonstrator", "hit", false, 2.0);
  std::vector<SegmentEvent> events;
  for (int i = 0; i < 90; ++i)
    for (const auto& e : s.update(i / 30.0)) events.push_back(e);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].source, SegmentEvent::Source::Oracle);
  EXPECT_EQ(events[0].ground_truth, "hit");
  EXPECT_DOUBLE_EQ(events[0].start, 1.0);
  EXPECT_DOUBLE_EQ(events[1].end, 2.0);
  EXPECT_NEAR(events[1].frames, 30, 1);
}

TEST(Segmentation, NoGestureIsFoundWhileTheObserverItselfMoves) {
  // The same gesture twice; during the first the observer executes a primitive of its own (its own events).
  // Only the second is a gesture of the other robot.
  SyntheticScene scene;
  PerceptionOptions o;
  o.motion.own_robot = "me";
  TruthPipeline p(o);
  p.perception->addPrimitiveEvent("me", "block", true, 1.3);
  p.perception->addPrimitiveEvent("me", "block", false, 3.3);
  const FigurePose rest = restPose(160, 150, 28);
  const std::vector<Shown> shown = {{0, 1.5, 3.0}, {0, 4.5, 6.0}};
  std::vector<SegmentEvent> ended;
  playSequence(rest, shown, 7.5, [&](int i, const FigurePose& pose, double t) {
    for (const auto& e : p.step(scene, pose, t, i).segments)
      if (e.phase == SegmentEvent::Phase::Ended) ended.push_back(e);
  });
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_NEAR(ended[0].start, 4.5, 0.3);
  EXPECT_NEAR(ended[0].end, 6.0, 0.3);
}

TEST(Segmentation, GesturesWithPausesAreFoundWithin300ms) {
  SyntheticScene scene;
  TruthPipeline p;
  const FigurePose rest = restPose(160, 150, 28);
  const std::vector<Shown> shown = {{0, 1.5, 3.0}, {1, 4.5, 6.5}, {2, 8.0, 9.5}};
  std::vector<SegmentEvent> events;
  int idle_gesture_frames = 0;
  playSequence(rest, shown, 11.5, [&](int i, const FigurePose& pose, double t) {
    const PerceptionResult r = p.step(scene, pose, t, i);
    for (const auto& e : r.segments) events.push_back(e);
    if (t < 1.4 && r.in_gesture) ++idle_gesture_frames;
  });
  EXPECT_EQ(idle_gesture_frames, 0);
  std::vector<std::pair<double, double>> found;
  for (const auto& e : events)
    if (e.phase == SegmentEvent::Phase::Ended) found.push_back({e.start, e.end});
  ASSERT_EQ(found.size(), shown.size());
  for (std::size_t i = 0; i < shown.size(); ++i) {
    EXPECT_NEAR(found[i].first, shown[i].start, 0.3) << "gesture " << i;
    EXPECT_NEAR(found[i].second, shown[i].end, 0.3) << "gesture " << i;
  }
}

TEST(FeedbackLight, RedGreenAndOffAreTellable) {
  SyntheticScene scene;
  FeedbackLightDetector d(FeedbackLightOptions{});
  for (double head : {20.0, 36.0})
    for (LedColour c : {LedColour::Off, LedColour::Red, LedColour::Green}) {
      FigurePose pose = restPose(150, 140, head);
      pose.led = c;
      FigureTruth t;
      const cv::Mat bgr = scene.render(pose, 3, &t);
      SubjectDetection s;
      s.found = true;
      s.head = t.head_box;
      s.torso = t.torso_box;
      const FeedbackLightReading r = d.read(bgr, false, s);
      EXPECT_EQ(r.colour, c) << "head " << head << " lit " << r.lit_fraction;
      EXPECT_GT(r.confidence, 0.5);
      cv::Mat rgb;
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
      EXPECT_EQ(d.read(rgb, true, s).colour, c) << "channel order ignored";
    }
}

// Training data for the detector test: figures at random places, sizes, poses and LED colours.
std::vector<LabelledImage> syntheticTrainingSet(int n, std::uint32_t first_background, std::uint32_t seed,
                                                std::vector<FigureTruth>* truths = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<LabelledImage> out;
  std::vector<SyntheticScene> scenes;
  for (std::uint32_t b = 0; b < 3; ++b) scenes.emplace_back(SceneOptions{{320, 240}, first_background + b, 2.0});
  for (int i = 0; i < n; ++i) {
    const double head = 18 + 22 * u(rng);
    FigurePose pose = restPose(70 + 180 * u(rng), 30 + 1.15 * head + 1.0 * head + (150 - 2.15 * head) * u(rng), head);
    pose = gesturePose(pose, static_cast<int>(3 * u(rng)), u(rng));
    pose.led = static_cast<LedColour>(static_cast<int>(3 * u(rng)));
    FigureTruth t;
    LabelledImage li;
    cv::cvtColor(scenes[i % 3].render(pose, i, &t), li.grey, cv::COLOR_BGR2GRAY);
    li.heads = {t.head_box};
    li.torsos = {t.torso_box};
    out.push_back(li);
    if (truths) truths->push_back(t);
  }
  return out;
}

TEST(SubjectDetection, TrainedHogSvmFindsHeadAndTorsoOnUnseenBackgrounds) {
  TrainReport head_report;
  const auto train = syntheticTrainingSet(80, 1, 7);
  HogSvmDetectorFile file;
  file.head = trainHogSvm(train, "head", TrainOptions{}, &head_report);
  file.torso = trainHogSvm(train, "torso", TrainOptions{});
  EXPECT_GT(head_report.train_accuracy, 0.95);
  // Round trip through the detector file.
  const std::string path = ::testing::TempDir() + "/synthetic_detector.yaml";
  file.save(path);
  const HogSvmDetectorFile loaded = HogSvmDetectorFile::load(path);
  ASSERT_EQ(loaded.head.detector.size(), file.head.detector.size());

  std::vector<FigureTruth> truths;
  const auto test = syntheticTrainingSet(60, 11, 99, &truths);  // other backgrounds, other poses
  int head_ok = 0, torso_ok = 0, head_ok_with_torso = 0;
  for (std::size_t i = 0; i < test.size(); ++i) {
    DetectorOptions o;
    o.require_torso = false;
    HogSvmSubjectDetector d(o, loaded);  // fresh per image: every image is a first frame (full search)
    const SubjectDetection s = d.detect(test[i].grey);
    head_ok += s.found && iou(s.head, truths[i].head_box) >= 0.6;
    torso_ok += s.found && iou(s.torso, truths[i].torso_box) >= 0.6;
    // Requiring a detected torso to acquire a subject trades some recall (arms drawn over the torso) for precision.
    HogSvmSubjectDetector strict(DetectorOptions{}, loaded);
    const SubjectDetection t = strict.detect(test[i].grey);
    head_ok_with_torso += t.found && iou(t.head, truths[i].head_box) >= 0.6;
  }
  EXPECT_GE(head_ok, 0.95 * test.size());
  EXPECT_GE(torso_ok, 0.9 * test.size());
  EXPECT_GE(head_ok_with_torso, 0.85 * test.size());
  // Empty scenes: nothing is found.
  int false_detections = 0;
  for (std::uint32_t b = 20; b < 30; ++b) {
    SyntheticScene empty(SceneOptions{{320, 240}, b, 2.0});
    cv::Mat grey;
    cv::cvtColor(empty.background(), grey, cv::COLOR_BGR2GRAY);
    HogSvmSubjectDetector d(DetectorOptions{}, loaded);
    false_detections += d.detect(grey).found;
  }
  EXPECT_LE(false_detections, 1);
}

TEST(SubjectDetection, BadDetectorFilesAreNamed) {
  DetectorOptions o;
  o.type = "hog_svm";
  o.hog_svm_file = "/nonexistent/detector.yaml";
  try {
    makeSubjectDetector(o);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/detector.yaml"), std::string::npos) << e.what();
  }
  o.type = "haar";
  o.face_cascade = "/nonexistent/face.xml";
  EXPECT_THROW(makeSubjectDetector(o), std::runtime_error);
  o.face_cascade = DetectorOptions{}.face_cascade;  // the stock cascade of opencv-data loads
  auto haar = makeSubjectDetector(o);
  const cv::Mat blank(240, 320, CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(haar->detect(blank).found);
}

TEST(Options, ConfigFileLoadsAndBadValuesAreNamed) {
  const PerceptionOptions o = loadOptionsFile(std::string(GL_SOURCE_DIR) + "/config/perception.yaml");
  EXPECT_EQ(o.working_width, 320);
  EXPECT_EQ(o.segmenter.mode, "motion");
  const std::string bad = ::testing::TempDir() + "/bad_perception.yaml";
  std::ofstream(bad) << "motion:\n  history: many\n";
  try {
    loadOptionsFile(bad);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("motion/history"), std::string::npos) << e.what();
  }
}

TEST(Pipeline, RejectsOrConvertsUnusualImages) {
  TruthPipeline p;
  const cv::Mat deep(240, 320, CV_16UC3, cv::Scalar(1000, 1000, 1000));
  const PerceptionResult bad = p.perception->process(deep, false, 0.0, 1);
  EXPECT_FALSE(bad.ok);
  EXPECT_FALSE(bad.error.empty());
  EXPECT_FALSE(p.perception->process(cv::Mat(8, 8, CV_8UC3), false, 0.0, 2).ok);
  SyntheticScene big(SceneOptions{{640, 480}, 1, 2.0});
  FigureTruth t;
  const cv::Mat frame = big.render(restPose(320, 280, 60), 1, &t);
  const PerceptionResult r = p.perception->process(frame, false, 0.1, 3);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.image.cols, 320);
  EXPECT_DOUBLE_EQ(r.scale, 0.5);
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  EXPECT_TRUE(p.perception->process(grey, false, 0.2, 4).ok);
  cv::Mat bgra;
  cv::cvtColor(frame, bgra, cv::COLOR_BGR2BGRA);
  EXPECT_TRUE(p.perception->process(bgra, false, 0.3, 5).ok);
  EXPECT_EQ(drawDebug(r).type(), CV_8UC3);
}

TEST(Pipeline, MixedEncodingsInOneStreamNeverWriteIntoAnInputImage) {
  // A mono8 frame in an rgb8 stream killed the nodelet manager: the grey working image was a view of that
  // message's buffer, and the next colour frame's conversion wrote into it after it had been freed. Here the
  // inputs stay alive and are compared afterwards: any write into one of them is caught without a crash.
  TruthPipeline p;
  SyntheticScene scene(SceneOptions{{320, 240}, 1, 1.0});
  std::vector<cv::Mat> inputs, copies;
  for (int i = 0; i < 12; ++i) {
    FigureTruth t;
    cv::Mat frame = scene.render(restPose(160, 140, 30 + 5 * (i % 4)), 1, &t);
    if (i % 3 == 1) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);  // every third frame mono
    if (i % 5 == 4) cv::cvtColor(frame, frame, frame.channels() == 1 ? cv::COLOR_GRAY2BGRA : cv::COLOR_BGR2BGRA);
    inputs.push_back(frame);
    copies.push_back(frame.clone());
    const PerceptionResult r = p.perception->process(frame, i % 2 == 0, 0.1 * i, static_cast<std::uint32_t>(i));
    EXPECT_TRUE(r.ok) << "frame " << i << ": " << r.error;
  }
  for (std::size_t i = 0; i < inputs.size(); ++i)
    EXPECT_EQ(cv::norm(inputs[i], copies[i], cv::NORM_INF), 0.0) << "input " << i << " was written to";
  // a new size is a new camera: it starts afresh instead of feeding the old background model
  FigureTruth t;
  SyntheticScene other(SceneOptions{{160, 120}, 1, 0.5});
  EXPECT_TRUE(p.perception->process(other.render(restPose(80, 70, 15), 1, &t), false, 2.0, 20).ok);
}

// Live tuning (issue #25): retune() between two frames. Raising the start threshold out of reach after the first
// gesture leaves the second unsegmented, while the first, found under the old threshold, was.
TEST(Retune, ARaisedStartThresholdSegmentsNoMoreGestures) {
  SyntheticScene scene;
  TruthPipeline p;
  const FigurePose rest = restPose(160, 150, 28);
  const std::vector<Shown> shown = {{0, 1.5, 3.0}, {0, 4.5, 6.0}};
  std::vector<SegmentEvent> ended;
  bool retuned = false;
  playSequence(rest, shown, 7.5, [&](int i, const FigurePose& pose, double t) {
    if (t >= 3.8 && !retuned) {
      PerceptionOptions o = p.perception->options();
      o.segmenter.start_threshold = 1.0;
      p.perception->retune(o);
      retuned = true;
    }
    for (const auto& e : p.step(scene, pose, t, i).segments)
      if (e.phase == SegmentEvent::Phase::Ended) ended.push_back(e);
  });
  ASSERT_TRUE(retuned);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_NEAR(ended[0].start, 1.5, 0.3);
  EXPECT_EQ(p.perception->options().segmenter.start_threshold, 1.0);
}

TEST(Retune, OnlyLiveSettingsAndValidOnesChange) {
  TruthPipeline p;
  PerceptionOptions o = p.perception->options();
  o.motion.history = 100;  // not live: the background model depends on it
  EXPECT_THROW(p.perception->retune(o), gesture_learning::common::SettingError);
  o = p.perception->options();
  o.segmenter.stop_threshold = o.segmenter.start_threshold + 0.1;  // breaks the hysteresis rule
  EXPECT_THROW(p.perception->retune(o), gesture_learning::common::SettingError);
  EXPECT_EQ(p.perception->options().segmenter.stop_threshold, PerceptionOptions{}.segmenter.stop_threshold);
  o = p.perception->options();
  o.light.min_value = 200;
  o.detector.score_offset = 0.5;
  p.perception->retune(o);
  EXPECT_EQ(p.perception->options().light.min_value, 200);
  EXPECT_EQ(p.perception->options().detector.score_offset, 0.5);
}
