// The robot bridge's core (robot/trajectory_tracker.h): a robot that follows a primitive's joint trajectory, even
// trailing it, succeeds; one that does not move, leaves out a joint, or never answers fails with the reason; a
// trajectory with unknown joints, non-increasing times or positions outside the limits is refused, named.
#include "gesture_learning/robot/trajectory_tracker.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/world.h"

#include <gtest/gtest.h>

using namespace gesture_learning;
using robot::TrajectoryTracker;

namespace {

std::string packagePath(const std::string& relative) { return std::string(GL_SOURCE_DIR) + "/" + relative; }

const sim::RobotModel& model() {
  static const sim::RobotModel m = sim::RobotModel::fromFile(packagePath("urdf/nao.urdf"));
  return m;
}

const sim::JointTrajectory& hit() {
  static const sim::JointTrajectory t = [] {
    const sim::SimConfig c = sim::loadSimConfig(packagePath("config/sim.yaml"));
    const sim::PrimitiveLibrary lib = sim::PrimitiveLibrary::fromFile(packagePath("config/primitives.yaml"));
    const std::vector<double> rest = sim::restPosture(c, model());
    return sim::primitiveTrajectory(*lib.find("hit"), model(), rest, rest);
  }();
  return t;
}

constexpr double kStart = 10.0;

// Feeds joint states at 30 Hz from `from` to `to` (s after the start), positions given by `robot(tau)`.
template <class Robot>
TrajectoryTracker::State run(TrajectoryTracker& tracker, Robot robot, double to, double from = 0.0) {
  for (double tau = from; tau <= to; tau += 1.0 / 30) {
    robot::JointSample s;
    s.time = kStart + tau;
    s.names = hit().joint_names;
    s.positions = robot(tau);
    tracker.addJointState(s);
    if (tracker.update(kStart + tau) != TrajectoryTracker::State::Running) break;
  }
  return tracker.update(kStart + to);
}

}  // namespace

TEST(TrajectoryTracker, ARobotThatFollowsSucceeds) {
  TrajectoryTracker tracker(hit(), kStart);
  const double end = hit().points.back().time;
  EXPECT_EQ(run(tracker, [](double tau) { return robot::positionsAt(hit(), tau); }, end + 0.4),
            TrajectoryTracker::State::Succeeded) << tracker.message();
  EXPECT_LT(tracker.worstError(), 1e-9);
}

TEST(TrajectoryTracker, ARobotTrailingWithinTheLagSucceeds) {
  TrajectoryTracker tracker(hit(), kStart);
  const double end = hit().points.back().time;
  EXPECT_EQ(run(tracker, [](double tau) { return robot::positionsAt(hit(), tau - 0.15); }, end + 0.4),
            TrajectoryTracker::State::Succeeded) << tracker.message();
}

TEST(TrajectoryTracker, ARobotTrailingBeyondTheLagFails) {
  TrajectoryTracker tracker(hit(), kStart);
  const double end = hit().points.back().time;
  EXPECT_EQ(run(tracker, [](double tau) { return robot::positionsAt(hit(), tau - 0.6); }, end + 0.4),
            TrajectoryTracker::State::Failed);
  EXPECT_NE(tracker.message().find("does not follow"), std::string::npos) << tracker.message();
}

TEST(TrajectoryTracker, ARobotThatDoesNotMoveFails) {
  TrajectoryTracker tracker(hit(), kStart);
  const std::vector<double> still = hit().points.front().positions;
  EXPECT_EQ(run(tracker, [&](double) { return still; }, hit().points.back().time + 0.4), TrajectoryTracker::State::Failed);
  EXPECT_NE(tracker.message().find("does not follow the trajectory"), std::string::npos) << tracker.message();
  EXPECT_NE(tracker.message().find("rad from it at t="), std::string::npos) << tracker.message();
  EXPECT_GT(tracker.worstError(), 0.15);
}

TEST(TrajectoryTracker, ARobotThatNeverAnswersFails) {
  TrajectoryTracker tracker(hit(), kStart);
  EXPECT_EQ(tracker.update(kStart + 1.0), TrajectoryTracker::State::Running);
  EXPECT_EQ(tracker.update(kStart + 2.5), TrajectoryTracker::State::Failed);
  EXPECT_NE(tracker.message().find("does not answer"), std::string::npos) << tracker.message();
}

TEST(TrajectoryTracker, ARobotThatStopsShortOfTheEndFails) {
  TrajectoryTracker tracker(hit(), kStart);
  const double end = hit().points.back().time;
  // follows until the peak, then freezes there
  EXPECT_EQ(run(tracker, [](double tau) { return robot::positionsAt(hit(), std::min(tau, 1.5)); }, end + 1.0),
            TrajectoryTracker::State::Failed);
  EXPECT_NE(tracker.message().find("does not follow"), std::string::npos) << tracker.message();
}

TEST(TrajectoryTracker, JointStatesWithoutATrajectoryJointFail) {
  TrajectoryTracker tracker(hit(), kStart);
  robot::JointSample s;
  s.time = kStart + 0.1;
  s.names = {"HeadYaw"};
  s.positions = {0.0};
  tracker.addJointState(s);
  EXPECT_EQ(tracker.state(), TrajectoryTracker::State::Failed);
  EXPECT_NE(tracker.message().find("lack joint 'LShoulderPitch'"), std::string::npos) << tracker.message();
}

TEST(CheckTrajectory, TheExportedOneIsFineAndBadOnesAreNamed) {
  EXPECT_EQ(robot::checkTrajectory(hit(), model()), "");
  auto message = [](void (*edit)(sim::JointTrajectory&)) {
    sim::JointTrajectory t = hit();
    edit(t);
    return robot::checkTrajectory(t, model());
  };
  EXPECT_NE(message([](sim::JointTrajectory& t) { t.joint_names[2] = "LElbowPitch"; }).find("unknown joint 'LElbowPitch'"),
            std::string::npos);
  EXPECT_NE(message([](sim::JointTrajectory& t) { t.joint_names[0] = "base_x"; }).find("unknown joint 'base_x'"),
            std::string::npos);
  EXPECT_NE(message([](sim::JointTrajectory& t) { t.joint_names[1] = t.joint_names[0]; }).find("named twice"),
            std::string::npos);
  EXPECT_NE(message([](sim::JointTrajectory& t) { t.points[3].time = t.points[2].time; }).find("point 3"),
            std::string::npos);
  EXPECT_NE(message([](sim::JointTrajectory& t) { t.points[3].time = t.points[2].time; }).find("strictly increase"),
            std::string::npos);
  EXPECT_NE(message([](sim::JointTrajectory& t) { t.points[1].positions[3] = 1.0; }).find("LElbowRoll = 1 is outside"),
            std::string::npos);
  EXPECT_NE(message([](sim::JointTrajectory& t) { t.points[1].positions.pop_back(); }).find("7 positions for 8 joints"),
            std::string::npos);
  EXPECT_NE(message([](sim::JointTrajectory& t) { t.points.clear(); }).find("no points"), std::string::npos);
}
