// Scripted feature graphs and gesture segments -> Recognition nodelets in one manager.
// /learner has a test model: a hit must come back classified exactly as the core library classifies it, with a
// marker and (subscribed) the affinity image; a one-frame and an empty segment come back valid = false with the
// reason. /nomodel has a missing model file: it keeps running and answers valid = false naming the file; /wrongnames
// expects other class names than its model's and answers likewise.
#include "gesture_learning/FeatureGraph.h"
#include "gesture_learning/GestureClassification.h"
#include "gesture_learning/GestureSegment.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/synthetic.h"

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <visualization_msgs/Marker.h>

#include <functional>
#include <vector>

namespace rec = gesture_learning::recognition;
using gesture_learning::FeatureGraph;
using gesture_learning::GestureClassification;
using gesture_learning::GestureClassificationConstPtr;
using gesture_learning::GestureSegment;

namespace {

std::vector<GestureClassification> g_learner, g_nomodel, g_wrong;
std::vector<visualization_msgs::Marker> g_markers;
std::vector<sensor_msgs::Image> g_images;

void onLearner(const GestureClassificationConstPtr& m) { g_learner.push_back(*m); }
void onNoModel(const GestureClassificationConstPtr& m) { g_nomodel.push_back(*m); }
void onWrong(const GestureClassificationConstPtr& m) { g_wrong.push_back(*m); }
void onMarker(const visualization_msgs::MarkerConstPtr& m) { g_markers.push_back(*m); }
void onImage(const sensor_msgs::ImageConstPtr& m) { g_images.push_back(*m); }

bool waitFor(const std::function<bool()>& done, double seconds) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < deadline && !done()) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ros::spinOnce();
  return done();
}

FeatureGraph toMsg(const gesture_learning::common::FeatureGraph& g) {
  FeatureGraph m;
  m.header.stamp = ros::Time(g.stamp);
  m.header.frame_id = "learner/camera";
  m.subject_found = g.subject_found;
  m.head_size_px = g.head_size_px;
  for (const auto& v : g.vertices) {
    gesture_learning::FeatureVertex mv;
    mv.kind = static_cast<uint8_t>(v.kind);
    mv.x = v.x, mv.y = v.y, mv.confidence = v.confidence, mv.parent = static_cast<int16_t>(v.parent);
    m.vertices.push_back(mv);
  }
  for (const auto& e : g.edges) {
    gesture_learning::FeatureEdge me;
    me.source = e.source, me.target = e.target, me.length = e.length, me.angle = e.angle;
    m.edges.push_back(me);
  }
  return m;
}

GestureSegment segment(uint32_t id, uint8_t phase, double start, double end, uint32_t frames) {
  GestureSegment s;
  s.header.stamp = ros::Time(end > 0 ? end : start);
  s.header.frame_id = "learner/camera";
  s.id = id;
  s.phase = phase;
  s.source = GestureSegment::MOTION;
  s.start = ros::Time(start);
  s.end = ros::Time(end);
  s.frames = frames;
  return s;
}

}  // namespace

TEST(RecognitionNodelet, ClassifiesEndedSegmentsAndReportsWhatItCannot) {
  ros::NodeHandle nh, pnh("~");
  std::string detectors_file, classifier_file;
  ASSERT_TRUE(pnh.getParam("detectors_file", detectors_file));
  ASSERT_TRUE(pnh.getParam("classifier_file", classifier_file));

  ros::Publisher lf = nh.advertise<FeatureGraph>("/learner/features", 100);
  ros::Publisher ls = nh.advertise<GestureSegment>("/learner/segment", 10);
  ros::Publisher nf = nh.advertise<FeatureGraph>("/nomodel/features", 100);
  ros::Publisher ns = nh.advertise<GestureSegment>("/nomodel/segment", 10);
  ros::Subscriber s1 = nh.subscribe("/learner/gesture", 10, onLearner);
  ros::Subscriber s2 = nh.subscribe("/nomodel/gesture", 10, onNoModel);
  ros::Subscriber s3 = nh.subscribe("/learner/gesture_marker", 10, onMarker);
  ros::Subscriber s4 = nh.subscribe("/learner/affinity_image", 10, onImage);
  ros::Publisher ws = nh.advertise<GestureSegment>("/wrongnames/segment", 10);
  ros::Subscriber s5 = nh.subscribe("/wrongnames/gesture", 10, onWrong);
  ASSERT_TRUE(waitFor([&] {
    return lf.getNumSubscribers() && ls.getNumSubscribers() && nf.getNumSubscribers() && ns.getNumSubscribers() &&
           s1.getNumPublishers() && s2.getNumPublishers() && s3.getNumPublishers() && s4.getNumPublishers() &&
           ws.getNumSubscribers() && s5.getNumPublishers();
  }, 20.0)) << "the Recognition nodelets did not come up";

  const auto hit = rec::syntheticGesture("hit", 30, 0.02, 4, 1.0);
  const double start = hit.front().stamp, end = hit.back().stamp;
  for (auto* p : {&ls, &ns}) p->publish(segment(1, GestureSegment::STARTED, start, 0, 0));
  for (const auto& g : hit) {
    const FeatureGraph m = toMsg(g);
    lf.publish(m);
    nf.publish(m);
    ros::WallDuration(0.002).sleep();
  }
  for (auto* p : {&ls, &ns}) p->publish(segment(1, GestureSegment::ENDED, start, end, 30));
  ASSERT_TRUE(waitFor([] { return !g_learner.empty() && !g_nomodel.empty() && !g_markers.empty(); }, 10.0));

  // The same sequence through the core, after the float/time round trip of the messages.
  gesture_learning::common::FeatureGraphSequence received = hit;
  for (auto& g : received) g.stamp = ros::Time(g.stamp).toSec();
  const rec::Recogniser core(rec::AffinityParams{}, rec::loadDetectorBank(detectors_file),
                             rec::loadClassifier(classifier_file), 3);
  const rec::Classification expected = core.classify(received);

  const GestureClassification& c = g_learner.front();
  ASSERT_TRUE(c.valid) << c.error;
  EXPECT_EQ(c.segment.id, 1u);
  EXPECT_EQ(c.label, expected.label);
  ASSERT_EQ(c.class_names, (std::vector<std::string>{"hit", "hug"}));
  ASSERT_EQ(c.probabilities.size(), 2u);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(c.probabilities[k], expected.probabilities[k], 1e-5);
  EXPECT_NEAR(c.confidence, expected.confidence, 1e-5);
  EXPECT_GT(c.processing_ms, 0.f);
  EXPECT_EQ(c.header.frame_id, "learner/camera");

  const visualization_msgs::Marker& mk = g_markers.front();
  EXPECT_EQ(mk.type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(mk.header.frame_id, "demonstrator/base_footprint");
  EXPECT_NE(mk.text.find(expected.label), std::string::npos) << mk.text;
  EXPECT_GT(mk.pose.position.z, 0.0);

  ASSERT_TRUE(waitFor([] { return !g_images.empty(); }, 5.0)) << "no affinity image although subscribed";
  EXPECT_EQ(g_images.front().width, 30u);
  EXPECT_EQ(g_images.front().height, 30u);
  EXPECT_EQ(g_images.front().encoding, "mono8");

  const GestureClassification& n = g_nomodel.front();
  EXPECT_FALSE(n.valid);
  EXPECT_NE(n.error.find("/nonexistent/detectors.yaml"), std::string::npos) << n.error;
  EXPECT_TRUE(n.label.empty());

  // A one-frame segment and an empty one (no feature graphs in its time range): valid = false with the reason.
  // The segments are sent first: each waits for a graph at or after its end (segment_wait_s is beyond the test in
  // recognition_nodelet.test), so which connection delivers first does not matter. The graph at t1 + 12 closes
  // the empty segment [t1 + 10, t1 + 11].
  const double t1 = end + 1.0;
  ls.publish(segment(2, GestureSegment::ENDED, t1, t1, 1));
  ls.publish(segment(3, GestureSegment::ENDED, t1 + 10.0, t1 + 11.0, 0));
  lf.publish(toMsg(rec::syntheticGesture("hug", 1, 0.0, 1, t1)[0]));
  lf.publish(toMsg(rec::syntheticGesture("hug", 1, 0.0, 1, t1 + 12.0)[0]));
  ASSERT_TRUE(waitFor([] { return g_learner.size() >= 3; }, 10.0));
  EXPECT_FALSE(g_learner[1].valid);
  EXPECT_NE(g_learner[1].error.find("min_frames"), std::string::npos) << g_learner[1].error;
  EXPECT_FALSE(g_learner[2].valid);
  EXPECT_NE(g_learner[2].error.find("empty segment"), std::string::npos) << g_learner[2].error;
  // Configured for other class names than the model's: refused at start, reported per segment.
  ws.publish(segment(1, GestureSegment::ENDED, start, end, 30));
  ASSERT_TRUE(waitFor([] { return !g_wrong.empty(); }, 10.0));
  EXPECT_FALSE(g_wrong.front().valid);
  EXPECT_NE(g_wrong.front().error.find("class_names"), std::string::npos) << g_wrong.front().error;
  // The nodelet is still alive: a second model-less answer comes back too.
  ns.publish(segment(2, GestureSegment::ENDED, t1, t1, 1));
  EXPECT_TRUE(waitFor([] { return g_nomodel.size() >= 2; }, 10.0));
}

// The classifier seam in the nodelet: /lda classifies with a classifier of kind lda exactly as the core does;
// /badkind's classifier file has an unknown kind: it keeps running and answers valid = false naming file and field.
TEST(RecognitionNodelet, EveryClassifierKindAndAnUnknownOne) {
  ros::NodeHandle nh, pnh("~");
  std::string detectors_file, lda_file;
  ASSERT_TRUE(pnh.getParam("detectors_file", detectors_file));
  ASSERT_TRUE(pnh.getParam("lda_classifier_file", lda_file));
  std::vector<GestureClassification> lda, bad;
  ros::Publisher lf = nh.advertise<FeatureGraph>("/lda/features", 100);
  ros::Publisher ls = nh.advertise<GestureSegment>("/lda/segment", 10);
  ros::Publisher bs = nh.advertise<GestureSegment>("/badkind/segment", 10);
  ros::Subscriber s1 = nh.subscribe<GestureClassification>(
      "/lda/gesture", 10, [&](const GestureClassificationConstPtr& m) { lda.push_back(*m); });
  ros::Subscriber s2 = nh.subscribe<GestureClassification>(
      "/badkind/gesture", 10, [&](const GestureClassificationConstPtr& m) { bad.push_back(*m); });
  ASSERT_TRUE(waitFor([&] {
    return lf.getNumSubscribers() && ls.getNumSubscribers() && bs.getNumSubscribers() && s1.getNumPublishers() &&
           s2.getNumPublishers();
  }, 20.0)) << "the Recognition nodelets /lda and /badkind did not come up";

  const auto hug = rec::syntheticGesture("hug", 24, 0.02, 5, 100.0);
  const double start = hug.front().stamp, end = hug.back().stamp;
  ls.publish(segment(1, GestureSegment::ENDED, start, end, 24));
  bs.publish(segment(1, GestureSegment::ENDED, start, end, 24));
  for (const auto& g : hug) lf.publish(toMsg(g));
  lf.publish(toMsg(rec::syntheticGesture("hug", 1, 0.0, 1, end + 1.0)[0]));   // closes the segment
  ASSERT_TRUE(waitFor([&] { return !lda.empty() && !bad.empty(); }, 20.0));

  gesture_learning::common::FeatureGraphSequence received = hug;
  for (auto& g : received) g.stamp = ros::Time(g.stamp).toSec();
  const rec::Recogniser core(rec::AffinityParams{}, rec::loadDetectorBank(detectors_file),
                             std::shared_ptr<const rec::ClassifierKind>(rec::makeClassifier(lda_file)), 3);
  const rec::Classification expected = core.classify(received);
  const GestureClassification& c = lda.front();
  ASSERT_TRUE(c.valid) << c.error;
  EXPECT_EQ(c.label, expected.label);
  ASSERT_EQ(c.class_names, (std::vector<std::string>{"hit", "hug", "wave"}));
  ASSERT_EQ(c.probabilities.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.probabilities[k], expected.probabilities[k], 1e-5);

  EXPECT_FALSE(bad.front().valid);
  EXPECT_NE(bad.front().error.find("classifier_unknown_kind.yaml"), std::string::npos) << bad.front().error;
  EXPECT_NE(bad.front().error.find("field 'kind'"), std::string::npos) << bad.front().error;
  bs.publish(segment(2, GestureSegment::ENDED, end + 1.0, end + 1.0, 1));   // still alive
  EXPECT_TRUE(waitFor([&] { return bad.size() >= 2; }, 10.0));
}

// kind dtw_kernel in the nodelet: /dtw classifies the segment's sequence exactly as the core does; /badprotos'
// prototypes file is truncated: it keeps running and answers valid = false naming that file and its field.
TEST(RecognitionNodelet, DtwKernelAndATruncatedPrototypesFile) {
  ros::NodeHandle nh, pnh("~");
  std::string detectors_file, dtw_file;
  ASSERT_TRUE(pnh.getParam("detectors_file", detectors_file));
  ASSERT_TRUE(pnh.getParam("dtw_classifier_file", dtw_file));
  std::vector<GestureClassification> dtw, bad;
  ros::Publisher df = nh.advertise<FeatureGraph>("/dtw/features", 100);
  ros::Publisher ds = nh.advertise<GestureSegment>("/dtw/segment", 10);
  ros::Publisher bs = nh.advertise<GestureSegment>("/badprotos/segment", 10);
  ros::Subscriber s1 = nh.subscribe<GestureClassification>(
      "/dtw/gesture", 10, [&](const GestureClassificationConstPtr& m) { dtw.push_back(*m); });
  ros::Subscriber s2 = nh.subscribe<GestureClassification>(
      "/badprotos/gesture", 10, [&](const GestureClassificationConstPtr& m) { bad.push_back(*m); });
  ASSERT_TRUE(waitFor([&] {
    return df.getNumSubscribers() && ds.getNumSubscribers() && bs.getNumSubscribers() && s1.getNumPublishers() &&
           s2.getNumPublishers();
  }, 20.0)) << "the Recognition nodelets /dtw and /badprotos did not come up";

  const auto hit = rec::syntheticGesture("hit", 24, 0.02, 7, 200.0);
  const double start = hit.front().stamp, end = hit.back().stamp;
  ds.publish(segment(1, GestureSegment::ENDED, start, end, 24));
  bs.publish(segment(1, GestureSegment::ENDED, start, end, 24));
  for (const auto& g : hit) df.publish(toMsg(g));
  df.publish(toMsg(rec::syntheticGesture("hit", 1, 0.0, 1, end + 1.0)[0]));   // closes the segment
  ASSERT_TRUE(waitFor([&] { return !dtw.empty() && !bad.empty(); }, 20.0));

  gesture_learning::common::FeatureGraphSequence received = hit;
  for (auto& g : received) g.stamp = ros::Time(g.stamp).toSec();
  const rec::Recogniser core(rec::AffinityParams{}, rec::loadDetectorBank(detectors_file),
                             std::shared_ptr<const rec::ClassifierKind>(rec::makeClassifier(dtw_file)), 3);
  const rec::Classification expected = core.classify(received);
  const GestureClassification& c = dtw.front();
  ASSERT_TRUE(c.valid) << c.error;
  EXPECT_EQ(c.label, expected.label);
  ASSERT_EQ(c.class_names, (std::vector<std::string>{"hit", "hug"}));
  ASSERT_EQ(c.probabilities.size(), 2u);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(c.probabilities[k], expected.probabilities[k], 1e-5);

  EXPECT_FALSE(bad.front().valid);
  EXPECT_NE(bad.front().error.find("prototypes_truncated.yaml"), std::string::npos) << bad.front().error;
  EXPECT_NE(bad.front().error.find("field 'sequences'"), std::string::npos) << bad.front().error;
  bs.publish(segment(2, GestureSegment::ENDED, end + 1.0, end + 1.0, 1));   // still alive
  EXPECT_TRUE(waitFor([&] { return bad.size() >= 2; }, 10.0));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_recognition_nodelet");
  return RUN_ALL_TESTS();
}
