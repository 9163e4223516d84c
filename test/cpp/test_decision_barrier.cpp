#include "gesture_learning/common/decision_barrier.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

using gesture_learning::common::DecisionBarrier;
using gesture_learning::common::PendingDecision;

namespace {
const auto never = [] { return false; };
const auto ignore = [](const std::vector<PendingDecision>&) {};
}  // namespace

TEST(DecisionBarrier, DisabledHoldsNothing) {
  DecisionBarrier& b = DecisionBarrier::instance();
  b.configure(0);
  b.observe("cam/segment/1", 1.0);
  b.open("timeout", 2.0);
  EXPECT_TRUE(b.pending().empty());
  EXPECT_TRUE(b.wait(100.0, 0.01, never, ignore));
  EXPECT_FALSE(b.answer("cam/segment/1"));
}

TEST(DecisionBarrier, ObservationIsDueAMarginLater) {
  DecisionBarrier& b = DecisionBarrier::instance();
  b.configure(0.1);
  b.observe(DecisionBarrier::segmentKey("learner/cam", 3), 2.0);
  ASSERT_EQ(b.pending().size(), 1u);
  EXPECT_EQ(b.pending()[0].key, "learner/cam/segment/3");
  EXPECT_DOUBLE_EQ(b.pending()[0].due, 2.1);
  EXPECT_TRUE(b.dueBefore(2.1).empty());     // not yet: the clock may go up to its due time
  EXPECT_EQ(b.dueBefore(2.2).size(), 1u);
  EXPECT_TRUE(b.answer("learner/cam/segment/3"));
  EXPECT_FALSE(b.answer("learner/cam/segment/3"));  // answered once
  EXPECT_TRUE(b.pending().empty());
}

TEST(DecisionBarrier, WaitsUntilAnsweredAndReportsWhatItWaitsFor) {
  DecisionBarrier& b = DecisionBarrier::instance();
  b.configure(0.1);
  b.open("b", 1.0);
  b.open("a", 1.0);
  b.open("later", 5.0);
  std::vector<std::vector<PendingDecision>> seen;
  std::thread answerer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    b.answer("a");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    b.answer("b");
  });
  EXPECT_TRUE(b.wait(2.0, 30.0, never, [&](const std::vector<PendingDecision>& due) { seen.push_back(due); }));
  answerer.join();
  ASSERT_EQ(seen.size(), 2u);   // {a, b}, then {b}; "later" is not due before 2.0
  ASSERT_EQ(seen[0].size(), 2u);
  EXPECT_EQ(seen[0][0].key, "a");
  ASSERT_EQ(seen[1].size(), 1u);
  EXPECT_EQ(seen[1][0].key, "b");
  EXPECT_EQ(b.pending().size(), 1u);
}

TEST(DecisionBarrier, TimesOutAndDrops) {
  DecisionBarrier& b = DecisionBarrier::instance();
  b.configure(0.1);
  b.open("dead node", 1.0);
  EXPECT_FALSE(b.wait(2.0, 0.1, never, ignore));
  const auto dropped = b.drop(2.0);
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].key, "dead node");
  EXPECT_TRUE(b.wait(2.0, 0.1, never, ignore));
}

TEST(DecisionBarrier, StopEndsTheWait) {
  DecisionBarrier& b = DecisionBarrier::instance();
  b.configure(0.1);
  b.open("x", 1.0);
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  EXPECT_FALSE(b.wait(2.0, 30.0, [&] { return stop.load(); }, ignore));
  stopper.join();
  b.configure(0);
}
