// Simulator -> Perception -> Recognition in one manager (sim_recognition.test): the demonstrator performs hug and hit
// (seed 3: hug, hit, hug, hit); the chain, with the shipped hit/hug model (models/two), must classify each performance
// it segments as the gesture the simulator says was performed (its ground truth, /primitive_events), so a recogniser
// that always gives the same answer fails; publish the rviz marker with each label; and CopyStats must show every
// camera image reached perception as the simulator's own object.
#include "gesture_learning/CopyStats.h"
#include "gesture_learning/GestureClassification.h"
#include "gesture_learning/PrimitiveEvent.h"

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <visualization_msgs/Marker.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using gesture_learning::GestureClassification;
using gesture_learning::PrimitiveEvent;

gesture_learning::CopyStats g_stats;
std::vector<GestureClassification> g_gestures;
std::vector<visualization_msgs::Marker> g_markers;
std::vector<PrimitiveEvent> g_events;

void onStats(const gesture_learning::CopyStatsConstPtr& s) { g_stats = *s; }
void onGesture(const gesture_learning::GestureClassificationConstPtr& g) { g_gestures.push_back(*g); }
void onMarker(const visualization_msgs::MarkerConstPtr& m) { g_markers.push_back(*m); }
void onEvent(const gesture_learning::PrimitiveEventConstPtr& e) {
  if (e->robot == "demonstrator") g_events.push_back(*e);
}

// One finished execution of the demonstrator, from the simulator's STARTED and ENDED events (simulated time).
struct Execution {
  std::string primitive;
  ros::Time start, end;
};

std::vector<Execution> executions() {
  std::map<uint32_t, Execution> byId;
  std::set<uint32_t> ended;
  for (const auto& e : g_events) {
    Execution& x = byId[e.execution_id];
    x.primitive = e.primitive;
    if (e.phase == PrimitiveEvent::STARTED) x.start = e.header.stamp;
    if (e.phase == PrimitiveEvent::ENDED) {
      x.end = e.header.stamp;
      ended.insert(e.execution_id);
    }
  }
  std::vector<Execution> out;
  for (const auto& [id, x] : byId)
    if (ended.count(id) && !x.start.isZero()) out.push_back(x);
  return out;
}

// The gesture a classified segment shows: the finished execution its [start, end] overlaps most ("" if none).
std::string shown(const GestureClassification& g, const std::vector<Execution>& runs) {
  std::string best;
  double most = 0;
  for (const auto& x : runs) {
    const double overlap = (std::min(g.segment.end, x.end) - std::max(g.segment.start, x.start)).toSec();
    if (overlap > most) most = overlap, best = x.primitive;
  }
  return best;
}

// Every gesture of the set has a valid classification of one of its performances (right or wrong).
bool everyGestureClassified() {
  const auto runs = executions();
  std::set<std::string> seen;
  for (const auto& g : g_gestures)
    if (g.valid) seen.insert(shown(g, runs));
  return seen.count("hit") && seen.count("hug");
}

TEST(SimRecognition, ClassifiesEachGestureAsPerformedWithoutImageCopies) {
  ros::NodeHandle nh, pnh("~");
  double timeout = 60;
  pnh.param("timeout", timeout, 60.0);
  ros::Subscriber a = nh.subscribe("/learner/copy_stats", 100, onStats);
  ros::Subscriber b = nh.subscribe("/learner/gesture", 100, onGesture);
  ros::Subscriber c = nh.subscribe("/learner/gesture_marker", 100, onMarker);
  ros::Subscriber d = nh.subscribe("/primitive_events", 100, onEvent);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < deadline &&
         !(everyGestureClassified() && g_markers.size() >= g_gestures.size())) {
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
  }
  const auto runs = executions();
  ASSERT_FALSE(g_gestures.empty()) << "no GestureClassification within " << timeout << " s (" << g_stats.received
                                   << " images reached perception, " << runs.size() << " gestures performed)";
  int valid = 0;
  std::set<std::string> right;
  for (std::size_t i = 0; i < g_gestures.size(); ++i) {
    const GestureClassification& g = g_gestures[i];
    std::ostringstream where;
    where << "classification " << i + 1 << " of segment [" << g.segment.start.toSec() << ", "
          << g.segment.end.toSec() << "]";
    if (!g.valid) continue;
    ++valid;
    ASSERT_EQ(std::set<std::string>(g.class_names.begin(), g.class_names.end()),
              (std::set<std::string>{"hit", "hug"})) << where.str();
    ASSERT_EQ(g.probabilities.size(), 2u) << where.str();
    EXPECT_NEAR(g.probabilities[0] + g.probabilities[1], 1.0, 1e-5) << where.str();
    // the label is the most probable class (in the model's order), and the confidence its probability
    const std::size_t top = g.probabilities[1] > g.probabilities[0] ? 1 : 0;
    EXPECT_EQ(g.label, g.class_names[top]) << where.str();
    EXPECT_FLOAT_EQ(g.confidence, g.probabilities[top]) << where.str();
    EXPECT_GE(g.segment.frames, 3u) << where.str();
    EXPECT_LT(g.segment.start, g.segment.end) << where.str();
    // the gesture the demonstrator performed during the segment, by the simulator's ground truth
    const std::string truth = shown(g, runs);
    if (truth.empty()) continue;  // a segment outside every performance: no truth to compare with
    EXPECT_EQ(g.label, truth) << where.str() << " (p_" << g.class_names[0] << " " << g.probabilities[0] << ")";
    if (g.label == truth) right.insert(truth);
    // one marker per classification, in the same order
    if (i < g_markers.size()) {
      EXPECT_EQ(g_markers[i].text.rfind(g.label + " ", 0), 0u) << where.str() << ": marker " << g_markers[i].text;
    }
  }
  ASSERT_GT(valid, 0) << "only invalid classifications, first error: " << g_gestures.front().error;
  EXPECT_EQ(right, (std::set<std::string>{"hit", "hug"}))
      << "not every gesture was recognised as performed (" << g_gestures.size() << " classifications, "
      << runs.size() << " performances, waited up to " << timeout << " s)";
  ASSERT_FALSE(g_markers.empty()) << "no marker on /learner/gesture_marker";
  EXPECT_EQ(g_markers.back().header.frame_id, "demonstrator/base_footprint");
  ASSERT_GT(g_stats.received, 30u) << "too few images reached perception";
  EXPECT_EQ(g_stats.copies, 0u) << "camera images were copied on " << g_stats.topic;
  EXPECT_EQ(g_stats.unknown, 0u);
  EXPECT_EQ(g_stats.zero_copy, g_stats.received);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_recognition");
  return RUN_ALL_TESTS();
}
