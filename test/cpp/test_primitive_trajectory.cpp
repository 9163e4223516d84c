// Primitives as joint trajectories (sim/trajectory.h): for every shipped primitive, the exported trajectory's
// positions, put through the model's forward kinematics, bring each hand to its waypoints within the IK tolerance;
// every point is inside the URDF's joint limits, its velocities inside the URDF's velocity limits; times increase.
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/trajectory.h"
#include "gesture_learning/sim/world.h"
#include "sim_test_files.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace gesture_learning::sim;

namespace {

using test_files::library;
using test_files::model;
const SimConfig& config() { return test_files::shippedConfig(); }

// The hand of `arm` in the torso frame by RobotModel's own forward kinematics (not the IK's chain solver).
Eigen::Vector3d hand(const std::vector<double>& q, const std::string& arm) {
  return test_files::linkIn(q, armTipLink(arm), "torso");
}

// The full joint vector at a trajectory point: the start posture with the trajectory's joints set.
std::vector<double> postureAt(const JointTrajectory& t, const TrajectoryPoint& p, const std::vector<double>& q0) {
  std::vector<double> q = q0;
  for (std::size_t j = 0; j < t.joint_names.size(); ++j)
    q[static_cast<std::size_t>(model().jointIndex(t.joint_names[j]))] = p.positions[j];
  return q;
}

class EveryPrimitive : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(EveryPrimitive, ReachesItsWaypointsWithinLimits) {
  const Primitive& p = *library().find(GetParam());
  const std::vector<double> rest = restPosture(config(), model());
  TrajectoryOptions options;
  options.ik_tolerance = config().ik_tolerance;
  options.control_period = 1.0 / config().physics_rate;
  const JointTrajectory t = primitiveTrajectory(p, model(), rest, rest, options);

  const std::vector<std::string> nao{"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
                                     "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll"};
  EXPECT_EQ(t.joint_names, nao);
  ASSERT_GE(t.points.size(), 2u);
  EXPECT_EQ(t.points.front().time, 0.0);
  EXPECT_NEAR(t.points.back().time, p.duration(), 1e-9);
  for (std::size_t k = 1; k < t.points.size(); ++k)
    EXPECT_GT(t.points[k].time, t.points[k - 1].time) << "point " << k;

  for (const TrajectoryPoint& pt : t.points) {
    ASSERT_EQ(pt.positions.size(), nao.size());
    ASSERT_EQ(pt.velocities.size(), nao.size());
    for (std::size_t j = 0; j < nao.size(); ++j) {
      const JointLimits& lim = model().joints()[static_cast<std::size_t>(model().jointIndex(nao[j]))];
      EXPECT_GE(pt.positions[j], lim.lower - 1e-9) << nao[j] << " at t=" << pt.time;
      EXPECT_LE(pt.positions[j], lim.upper + 1e-9) << nao[j] << " at t=" << pt.time;
      EXPECT_LE(std::abs(pt.velocities[j]), lim.velocity * (1 + 1e-9)) << nao[j] << " at t=" << pt.time;
    }
  }

  // Every arm waypoint: the point at its time puts the hand within the IK tolerance of the target.
  for (const Track& tr : p.tracks) {
    if (tr.isBase()) continue;
    const Eigen::Vector3d start = hand(rest, tr.effector);
    for (const Waypoint& w : tr.waypoints) {
      const Eigen::Vector3d target = tr.relative ? Eigen::Vector3d(start + w.value) : w.value;
      const TrajectoryPoint* at = nullptr;
      for (const TrajectoryPoint& pt : t.points)
        if (std::abs(pt.time - w.t) < 1e-9) at = &pt;
      ASSERT_NE(at, nullptr) << "no point at waypoint time " << w.t;
      const double error = (hand(postureAt(t, *at, rest), tr.effector) - target).norm();
      EXPECT_LE(error, config().ik_tolerance) << tr.effector << " waypoint at t=" << w.t;
    }
  }

  // Back where it started: the simulator's primitives start and end in the rest posture.
  const std::vector<double> end = postureAt(t, t.points.back(), rest);
  for (std::size_t j = 0; j < rest.size(); ++j) EXPECT_NEAR(end[j], rest[j], 1e-9) << model().joints()[j].name;
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryPrimitive, ::testing::ValuesIn(library().names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(PrimitiveTrajectory, AnUnreachableWaypointIsNamed) {
  const PrimitiveLibrary lib = PrimitiveLibrary::fromYaml(R"(
primitives:
  reach_far:
    role: gesture
    tracks:
      - effector: RArm
        waypoints:
          - {t: 0.5, xyz: [0.0, 0.0, 0.10]}
          - {t: 1.0, xyz: [0.60, 0.0, 0.0]}
)");
  const std::vector<double> rest = restPosture(config(), model());
  try {
    primitiveTrajectory(*lib.find("reach_far"), model(), rest, rest);
    FAIL() << "a waypoint 60 cm in front of the hand was exported";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'reach_far'"), std::string::npos) << what;
    EXPECT_NE(what.find("waypoint 1 of track RArm"), std::string::npos) << what;
  }
}

TEST(PrimitiveTrajectory, AWaypointTooSoonForTheJointsIsNamed) {
  // reachable (raise_left's target), but 0.05 s from the rest posture: faster than the shoulder can turn
  const PrimitiveLibrary lib = PrimitiveLibrary::fromYaml(R"(
primitives:
  snap:
    role: gesture
    tracks:
      - effector: LArm
        mode: absolute
        waypoints:
          - {t: 0.05, xyz: [0.03, 0.12, 0.30]}
)");
  const std::vector<double> rest = restPosture(config(), model());
  try {
    primitiveTrajectory(*lib.find("snap"), model(), rest, rest);
    FAIL() << "a raise in 0.05 s was exported";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("too soon for the joint velocity limits"), std::string::npos) << e.what();
  }
}

TEST(PrimitiveTrajectory, BaseOnlyPrimitiveHoldsTheArms) {
  const Primitive& evade = *library().find("evade");
  ASSERT_TRUE(hasBaseMotion(evade));
  const std::vector<double> rest = restPosture(config(), model());
  const JointTrajectory t = primitiveTrajectory(evade, model(), rest, rest);
  for (const TrajectoryPoint& pt : t.points)
    for (std::size_t j = 0; j < t.joint_names.size(); ++j)
      EXPECT_NEAR(pt.positions[j], rest[static_cast<std::size_t>(model().jointIndex(t.joint_names[j]))], 1e-12);
}

TEST(PrimitiveTrajectory, SamplePeriodMustBePositive) {
  const std::vector<double> rest = restPosture(config(), model());
  TrajectoryOptions o;
  o.sample_period = 0;
  EXPECT_THROW(primitiveTrajectory(*library().find("hit"), model(), rest, rest, o), std::runtime_error);
}
