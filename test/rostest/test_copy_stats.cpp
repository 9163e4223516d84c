// Reads CopyStats from a consumer nodelet and checks the zero-copy claim frame by frame.
// ~expect_copies (bool): false = every frame must arrive as the producer's own object and buffer;
//                        true  = the negative control, every frame must be reported as a copy.
// ~frames (int): how many frames to observe.
#include "gesture_learning/CopyStats.h"

#include <gtest/gtest.h>
#include <ros/ros.h>

namespace {

gesture_learning::CopyStats g_last;
int g_messages = 0;

void onStats(const gesture_learning::CopyStatsConstPtr& s) {
  g_last = *s;
  ++g_messages;
}

TEST(ZeroCopyWiring, EveryFrameIsClassifiedAsExpected) {
  ros::NodeHandle nh, pnh("~");
  bool expect_copies = false;
  int frames = 60;
  pnh.param("expect_copies", expect_copies, false);
  pnh.param("frames", frames, 60);
  ros::Subscriber sub = nh.subscribe("copy_stats", 100, onStats);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(40.0);
  while (ros::ok() && ros::WallTime::now() < deadline && g_last.received < static_cast<unsigned>(frames)) {
    ros::WallDuration(0.02).sleep();
    ros::spinOnce();
  }
  ASSERT_GE(g_last.received, static_cast<unsigned>(frames)) << "too few frames reached the consumer";
  EXPECT_EQ(g_last.unknown, 0u) << "frames not registered by the producer (producer in another process?)";
  if (expect_copies) {
    EXPECT_EQ(g_last.copies, g_last.received);
    EXPECT_EQ(g_last.zero_copy, 0u);
  } else {
    EXPECT_EQ(g_last.copies, 0u) << "a frame was copied on " << g_last.topic;
    EXPECT_EQ(g_last.zero_copy, g_last.received);
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_zero_copy_wiring");
  return RUN_ALL_TESTS();
}
