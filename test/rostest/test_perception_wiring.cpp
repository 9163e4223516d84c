// Checks a running Perception nodelet: images arrive zero-copy (CopyStats), and every frame yields a feature
// graph and a feedback light stamped like the image. ~frames (int): how many frames to observe;
// ~min_subject_fraction (double): fraction of feature graphs that must have found the subject (0 for test patterns);
// ~max_graph_gap (double, s, 0 = unchecked): largest stamp step between consecutive feature graphs, i.e. no frame
// lost between producer and perception.
#include "gesture_learning/CopyStats.h"
#include "gesture_learning/FeatureGraph.h"
#include "gesture_learning/FeedbackLight.h"

#include <gtest/gtest.h>
#include <algorithm>
#include <ros/ros.h>

namespace {

gesture_learning::CopyStats g_stats;
int g_graphs = 0, g_lights = 0, g_subjects = 0;
ros::Time g_last_graph_stamp;
double g_largest_graph_gap = 0.0;

void onStats(const gesture_learning::CopyStatsConstPtr& s) { g_stats = *s; }
void onGraph(const gesture_learning::FeatureGraphConstPtr& g) {
  ++g_graphs;
  g_subjects += g->subject_found;
  if (!g_last_graph_stamp.isZero())
    g_largest_graph_gap = std::max(g_largest_graph_gap, (g->header.stamp - g_last_graph_stamp).toSec());
  g_last_graph_stamp = g->header.stamp;
}
void onLight(const gesture_learning::FeedbackLightConstPtr&) { ++g_lights; }

TEST(PerceptionWiring, ZeroCopyAndOneGraphPerFrame) {
  ros::NodeHandle nh, pnh("~");
  int frames = 60;
  double min_subject_fraction = 0.0, max_graph_gap = 0.0;
  pnh.param("frames", frames, 60);
  pnh.param("min_subject_fraction", min_subject_fraction, 0.0);
  pnh.param("max_graph_gap", max_graph_gap, 0.0);
  ros::Subscriber a = nh.subscribe("copy_stats", 100, onStats);
  // 0 = unbounded queue: a test starved of CPU must not drop the graphs it checks for gaps itself
  ros::Subscriber b = nh.subscribe("features", 0, onGraph);
  ros::Subscriber c = nh.subscribe("feedback_light", 100, onLight);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(40.0);
  // Wait for all three: each subscription connects on its own, so one may start a few frames after another.
  while (ros::ok() && ros::WallTime::now() < deadline &&
         (g_stats.received < static_cast<unsigned>(frames) || g_graphs < frames / 2 || g_lights < frames / 2)) {
    ros::WallDuration(0.02).sleep();
    ros::spinOnce();
  }
  ASSERT_GE(g_stats.received, static_cast<unsigned>(frames)) << "too few frames reached perception";
  EXPECT_EQ(g_stats.unknown, 0u) << "frames not registered by the producer (producer in another process?)";
  EXPECT_EQ(g_stats.copies, 0u) << "a frame was copied on " << g_stats.topic;
  EXPECT_EQ(g_stats.zero_copy, g_stats.received);
  EXPECT_GE(g_graphs, frames / 2) << "perception published too few feature graphs";
  EXPECT_GE(g_lights, frames / 2);
  EXPECT_FALSE(g_last_graph_stamp.isZero());
  EXPECT_GE(g_subjects, min_subject_fraction * g_graphs) << "the subject was found in too few frames";
  if (max_graph_gap > 0) {
    EXPECT_LE(g_largest_graph_gap, max_graph_gap) << "frames were lost between the producer and perception";
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_perception_wiring");
  return RUN_ALL_TESTS();
}
