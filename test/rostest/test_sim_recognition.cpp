// Simulator -> Perception -> Recognition in one manager (sim_recognition.test): the demonstrator performs hit and
// hug; the chain must publish a valid GestureClassification with one of the model's classes, the rviz marker with
// that label, and CopyStats showing every camera image reached perception as the simulator's own object.
#include "gesture_learning/CopyStats.h"
#include "gesture_learning/GestureClassification.h"

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <visualization_msgs/Marker.h>

#include <vector>

namespace {

gesture_learning::CopyStats g_stats;
std::vector<gesture_learning::GestureClassification> g_gestures;
std::vector<visualization_msgs::Marker> g_markers;

void onStats(const gesture_learning::CopyStatsConstPtr& s) { g_stats = *s; }
void onGesture(const gesture_learning::GestureClassificationConstPtr& g) { g_gestures.push_back(*g); }
void onMarker(const visualization_msgs::MarkerConstPtr& m) { g_markers.push_back(*m); }

bool anyValid() {
  for (const auto& g : g_gestures)
    if (g.valid) return true;
  return false;
}

TEST(SimRecognition, ClassifiesAGestureWithoutImageCopies) {
  ros::NodeHandle nh, pnh("~");
  double timeout = 60;
  pnh.param("timeout", timeout, 60.0);
  ros::Subscriber a = nh.subscribe("/learner/copy_stats", 100, onStats);
  ros::Subscriber b = nh.subscribe("/learner/gesture", 100, onGesture);
  ros::Subscriber c = nh.subscribe("/learner/gesture_marker", 100, onMarker);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < deadline && !(anyValid() && !g_markers.empty())) {
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
  }
  ASSERT_FALSE(g_gestures.empty()) << "no GestureClassification within " << timeout << " s (" << g_stats.received
                                   << " images reached perception)";
  const gesture_learning::GestureClassification* valid = nullptr;
  for (const auto& g : g_gestures)
    if (g.valid && !valid) valid = &g;
  ASSERT_NE(valid, nullptr) << "only invalid classifications, first error: " << g_gestures.front().error;
  EXPECT_TRUE(valid->label == "hit" || valid->label == "hug") << valid->label;
  ASSERT_EQ(valid->probabilities.size(), 2u);
  EXPECT_NEAR(valid->probabilities[0] + valid->probabilities[1], 1.0, 1e-5);
  EXPECT_GE(valid->segment.frames, 3u);
  EXPECT_LT(valid->segment.start, valid->segment.end);
  ASSERT_FALSE(g_markers.empty()) << "no marker on /learner/gesture_marker";
  EXPECT_NE(g_markers.back().text.find(valid->label), std::string::npos) << g_markers.back().text;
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
