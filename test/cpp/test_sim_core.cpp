// The simulator core without ROS: kinematics against the URDF numbers (docs/anchors.md §3), IK on every
// primitive, joint limits, deterministic rendering, and the errors bad input must produce.
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/world.h"
#include "sim_test_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace gesture_learning::sim;

namespace {

using test_files::library;
using test_files::linkIn;
using test_files::model;
SimConfig config() { return test_files::shippedConfig(); }  // a copy: cases change their own

void expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-6) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "got " << a.transpose() << ", expected " << b.transpose();
}

void runUntilIdle(World& w, int robot, double max_s = 10.0) {
  const double t_end = w.time() + max_s;
  while (w.status(robot).running && w.time() < t_end) w.step();
}

}  // namespace

TEST(Kinematics, ZeroPoseMatchesNaoV5Numbers) {
  const std::vector<double> q(model().joints().size(), 0.0);
  expectNear(linkIn(q, "torso", "odom"), {0, 0, 0.333});
  expectNear(linkIn(q, "Neck", "torso"), {0, 0, 0.1265});
  expectNear(linkIn(q, "Head", "torso"), {0, 0, 0.1265});
  expectNear(linkIn(q, "LShoulder", "torso"), {0, 0.098, 0.100});
  expectNear(linkIn(q, "RShoulder", "torso"), {0, -0.098, 0.100});
  expectNear(linkIn(q, "LElbow", "torso"), {0.105, 0.098 + 0.015, 0.100});
  expectNear(linkIn(q, "RElbow", "torso"), {0.105, -0.098 - 0.015, 0.100});
  expectNear(linkIn(q, "l_wrist", "torso"), {0.105 + 0.05595, 0.113, 0.100});
  expectNear(linkIn(q, "l_gripper", "torso"), {0.105 + 0.05595 + 0.05775, 0.113, 0.100 - 0.01231});
  expectNear(linkIn(q, "r_gripper", "torso"), {0.105 + 0.05595 + 0.05775, -0.113, 0.100 - 0.01213});
  expectNear(linkIn(q, "CameraTop_frame", "Head"), {0.05871, 0, 0.06364});
}

TEST(Kinematics, Rep120FramesAndThePlanarBase) {
  const RobotModel& m = model();
  std::vector<double> q(m.joints().size(), 0.0);
  expectNear(linkIn(q, "base_link", "base_footprint"), {0, 0, 0.333});
  EXPECT_TRUE(m.linkPose(q, m.linkIndex("base_link")).isApprox(m.linkPose(q, m.linkIndex("torso"))));
  // base_x, base_y, base_yaw are the simulator's, above the URDF's root, and flagged so
  for (const char* j : {"base_x", "base_y", "base_yaw"})
    EXPECT_TRUE(m.joints()[static_cast<std::size_t>(m.jointIndex(j))].planar_base) << j;
  EXPECT_FALSE(m.joints()[static_cast<std::size_t>(m.jointIndex("HeadYaw"))].planar_base);
  EXPECT_EQ(m.xml().find("base_x"), std::string::npos);
  q[static_cast<std::size_t>(m.jointIndex("base_x"))] = 0.25;
  q[static_cast<std::size_t>(m.jointIndex("base_yaw"))] = M_PI / 2;
  const Eigen::Isometry3d foot = m.linkPose(q, m.footprintLink());
  expectNear(foot.translation(), {0.25, 0, 0});
  expectNear(foot.linear() * Eigen::Vector3d::UnitX(), {0, 1, 0});
  expectNear(linkIn(q, "torso", "odom"), {0.25, 0, 0.333});
}

TEST(Kinematics, JointsTurnAboutTheNaoAxes) {
  const RobotModel& m = model();
  std::vector<double> q(m.joints().size(), 0.0);
  q[static_cast<std::size_t>(m.jointIndex("HeadYaw"))] = M_PI / 2;      // look left: camera moves to +y
  expectNear(linkIn(q, "CameraTop_frame", "torso"), {0, 0.05871, 0.1265 + 0.06364});
  q.assign(q.size(), 0.0);
  q[static_cast<std::size_t>(m.jointIndex("LShoulderPitch"))] = M_PI / 2;  // positive pitch: arm points down
  expectNear(linkIn(q, "l_wrist", "torso"), {0, 0.113, 0.100 - 0.105 - 0.05595});
  q.assign(q.size(), 0.0);
  q[static_cast<std::size_t>(m.jointIndex("LShoulderRoll"))] = M_PI / 2 * 0.8;  // positive roll: left arm outwards
  EXPECT_GT(linkIn(q, "LElbow", "torso").y(), 0.098 + 0.09);
}

TEST(Kinematics, LimitsAreTheUrdfOnes) {
  const RobotModel& m = model();
  auto lim = [&](const char* n) { return m.joints()[static_cast<std::size_t>(m.jointIndex(n))]; };
  EXPECT_DOUBLE_EQ(lim("HeadPitch").lower, -0.671952);
  EXPECT_DOUBLE_EQ(lim("HeadPitch").upper, 0.514872);
  EXPECT_DOUBLE_EQ(lim("LShoulderRoll").lower, -0.314159);
  EXPECT_DOUBLE_EQ(lim("LShoulderRoll").upper, 1.32645);
  EXPECT_DOUBLE_EQ(lim("RShoulderRoll").lower, -1.32645);
  EXPECT_DOUBLE_EQ(lim("LElbowRoll").upper, -0.0349066);
  EXPECT_DOUBLE_EQ(lim("RElbowRoll").lower, 0.0349066);
  EXPECT_DOUBLE_EQ(lim("LWristYaw").upper, 1.82387);
  EXPECT_DOUBLE_EQ(lim("LElbowYaw").velocity, 8.26797);
}

// Every waypoint of every shipped primitive: IK from the rest posture along the path gets within 1 cm.
TEST(Ik, ReachesEveryWaypointOfEveryPrimitive) {
  World w(config(), model(), library());
  for (const std::string& name : library().names()) {
    const Primitive& p = *library().find(name);
    for (const Track& tr : p.tracks) {
      if (tr.isBase()) continue;
      const ArmIk& ik = w.arm(tr.effector);
      std::vector<double> q = w.restPosture();
      const Eigen::Vector3d start = ik.tipPosition(q);
      for (std::size_t wi = 0; wi < tr.waypoints.size(); ++wi) {
        const Eigen::Vector3d goal = tr.relative ? Eigen::Vector3d(start + tr.waypoints[wi].value) : tr.waypoints[wi].value;
        const IkResult r = ik.solve(goal, q, w.restPosture(), 0.01, 200);
        EXPECT_TRUE(r.reached) << name << " " << tr.effector << " waypoint " << wi << ": error " << r.error;
        EXPECT_LE((ik.tipPosition(q) - goal).norm(), 0.01) << name << " waypoint " << wi;
      }
    }
  }
}

TEST(Ik, ReportsAnUnreachableTarget) {
  World w(config(), model(), library());
  std::vector<double> q = w.restPosture();
  const IkResult r = w.arm("LArm").solve(Eigen::Vector3d(0.6, 0.1, 0.1), q, w.restPosture());
  EXPECT_FALSE(r.reached);
  EXPECT_GT(r.error, 0.3);
  const char* yaml = R"(primitives:
  reach_far: {role: gesture, tracks: [{effector: LArm, mode: absolute, waypoints: [{t: 0.5, xyz: [0.6, 0.1, 0.1]}]}]})";
  const PrimitiveLibrary lib = PrimitiveLibrary::fromYaml(yaml);
  World w2(config(), model(), lib);
  const std::string err = w2.startPrimitive(0, "reach_far", 1, false);
  EXPECT_NE(err.find("unreachable"), std::string::npos) << err;
  EXPECT_FALSE(w2.status(0).running);
  w2.step();  // still alive
}

// All primitives, perturbed with many seeds, executed to the end: never outside a joint limit, all succeed,
// and the actual effector passes within 1 cm (+ tracking tolerance) of every waypoint.
TEST(World, PrimitivesSucceedWithinJointLimits) {
  World w(config(), model(), library());
  const auto& lim = model().joints();
  for (int robot = 0; robot < 2; ++robot) {
    for (const std::string& name : library().names()) {
      for (std::uint32_t seed : {0u, 7u, 42u}) {
        ASSERT_EQ(w.startPrimitive(robot, name, seed, seed != 0), "") << name << " seed " << seed;
        const double t_end = w.time() + 20.0;
        while (w.status(robot).running && w.time() < t_end) {
          w.step();
          const auto& q = w.jointPositions(robot);
          for (std::size_t j = 0; j < q.size(); ++j) {
            ASSERT_GE(q[j], lim[j].lower - 1e-9) << lim[j].name << " in " << name;
            ASSERT_LE(q[j], lim[j].upper + 1e-9) << lim[j].name << " in " << name;
          }
        }
        EXPECT_TRUE(w.status(robot).finished);
        EXPECT_TRUE(w.status(robot).success) << name << " seed " << seed << ": " << w.status(robot).message;
        if (getenv("GL_VERBOSE")) std::cout << name << " seed " << seed << ": " << w.status(robot).message << "\n";
      }
    }
  }
}

TEST(World, EventsBracketTheExecutionAndTheRobotReturns) {
  World w(config(), model(), library());
  const Eigen::Vector3d torso0 = w.linkPose(0, model().linkIndex("torso")).translation();
  const double t0 = w.time();
  ASSERT_EQ(w.startPrimitive(0, "hit", 3, true), "");
  // halfway: the demonstrator has approached the learner
  for (int i = 0; i < static_cast<int>(1.5 * 120); ++i) w.step();
  EXPECT_NEAR(w.linkPose(0, model().linkIndex("torso")).translation().x() - torso0.x(), 0.25, 0.01);
  runUntilIdle(w, 0);
  const auto events = w.takeEvents();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(events[0].started);
  EXPECT_FALSE(events[1].started);
  EXPECT_EQ(events[0].primitive, "hit");
  EXPECT_EQ(events[0].execution_id, events[1].execution_id);
  EXPECT_EQ(events[0].seed, 3u);
  EXPECT_EQ(events[1].seed, 3u);
  EXPECT_NEAR(events[0].time, t0, 1e-9);
  EXPECT_NEAR(events[1].time - events[0].time, library().find("hit")->duration(), 0.02);
  EXPECT_TRUE(events[1].success);
  for (int i = 0; i < 60; ++i) w.step();
  EXPECT_NEAR((w.linkPose(0, model().linkIndex("torso")).translation() - torso0).norm(), 0.0, 1e-3);
}

TEST(World, SecondGoalWhileRunningIsRefused) {
  World w(config(), model(), library());
  ASSERT_EQ(w.startPrimitive(1, "evade", 1, false), "");
  const std::string err = w.startPrimitive(1, "block", 1, false);
  EXPECT_NE(err.find("already executing 'evade'"), std::string::npos) << err;
  EXPECT_EQ(w.startPrimitive(0, "hug", 1, false), "") << "the other robot is free";
  EXPECT_NE(w.startPrimitive(0, "no_such_gesture", 1, false).find("unknown primitive 'no_such_gesture'"), std::string::npos);
  runUntilIdle(w, 1);
  EXPECT_TRUE(w.status(1).success);
  EXPECT_EQ(w.status(1).primitive, "evade");
}

TEST(World, PerturbationIsSeededAndBounded) {
  const Primitive& hit = *library().find("hit");
  const Primitive a = library().perturbed(hit, 5), b = library().perturbed(hit, 5), c = library().perturbed(hit, 6);
  for (std::size_t wi = 0; wi < hit.tracks[0].waypoints.size(); ++wi) {
    const Eigen::Vector3d d = a.tracks[0].waypoints[wi].value - hit.tracks[0].waypoints[wi].value;
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.02 + 1e-12);
    EXPECT_GT(d.norm(), 0.0);
    EXPECT_EQ(a.tracks[0].waypoints[wi].value, b.tracks[0].waypoints[wi].value);
    EXPECT_NE(a.tracks[0].waypoints[wi].value, c.tracks[0].waypoints[wi].value);
  }
  EXPECT_EQ(a.tracks[1].waypoints[0].value, hit.tracks[1].waypoints[0].value) << "base motion is not perturbed";
}

TEST(Rendering, SameSeedGivesIdenticalImagesOtherSeedsDiffer) {
  auto render = [](std::uint32_t seed) {
    SimConfig c = config();
    c.randomise = true;
    c.seed = seed;
    World w(c, model(), library());
    w.startPrimitive(0, "hug", 11, true);
    for (int i = 0; i < 100; ++i) w.step();
    w.setLeds(0, LedColour::Green, 0);
    std::vector<std::uint8_t> img(320 * 240 * 3);
    w.renderCamera(1, img.data());
    return img;
  };
  const auto a = render(9), b = render(9), c = render(10);
  EXPECT_TRUE(a == b) << "same seed, different bytes";
  EXPECT_FALSE(a == c);
}

TEST(Rendering, LearnerSeesTheDemonstratorCentredWithLitLeds) {
  World w(config(), model(), library());
  w.setLeds(0, LedColour::Green, 0.5);
  std::vector<std::uint8_t> img(320 * 240 * 3);
  std::vector<std::uint16_t> tags(320 * 240);
  w.renderCamera(1, img.data(), tags.data());
  const ImageBox head = World::box(tags.data(), 320, 240, 0, BodyPart::Head);
  const ImageBox torso = World::box(tags.data(), 320, 240, 0, BodyPart::Torso);
  ASSERT_TRUE(head.visible);
  ASSERT_TRUE(torso.visible);
  EXPECT_NEAR((head.x0 + head.x1) / 2.0, 159.5, 3.0) << "robots face each other: the head is centred";
  EXPECT_LT(head.y1, torso.y1) << "head above torso";
  // Projection check: the head, ear to ear 0.138 m, at 1 m minus the camera's 6 cm offset, is fx * 0.138 / 0.94 px
  EXPECT_NEAR(head.x1 - head.x0 + 1, 272.0 * 0.138 / 0.94, 5.0);
  int green = 0;
  for (std::size_t i = 0; i < tags.size(); ++i)
    if (img[3 * i + 1] > 200 && img[3 * i] < 120 && img[3 * i + 2] < 120) ++green;
  EXPECT_GT(green, 30) << "lit eyes and chest button show green";
  // the light switches itself off after its duration
  for (int i = 0; i < 61; ++i) w.step();
  EXPECT_EQ(w.leds(0), LedColour::Off);
  w.renderCamera(1, img.data(), tags.data());
  green = 0;
  for (std::size_t i = 0; i < tags.size(); ++i)
    if (img[3 * i + 1] > 200 && img[3 * i] < 120 && img[3 * i + 2] < 120) ++green;
  EXPECT_EQ(green, 0);
}

TEST(BadInput, MalformedUrdfIsAClearError) {
  try {
    RobotModel::fromString("<robot name='x'><link name='a'/><joint name='j' type='revolute'>", "broken.urdf");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.urdf"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RobotModel::fromFile("/nonexistent/nao.urdf"), std::runtime_error);
  // the planar base's names belong to the simulator: a description that uses them is refused, named
  try {
    RobotModel::fromString("<robot name='x'><link name='odom'/><link name='a'/><joint name='j' type='revolute'>"
                           "<parent link='odom'/><child link='a'/><limit lower='-1' upper='1' velocity='1' effort='1'/>"
                           "</joint></robot>", "odom.urdf");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'odom' belongs to the simulator's planar base"), std::string::npos) << e.what();
  }
  // a root that is not base_footprint hangs below it
  const RobotModel other = RobotModel::fromString(
      "<robot name='x'><link name='base_link'/><link name='a'/><joint name='j' type='revolute'><parent link='base_link'/>"
      "<child link='a'/><origin xyz='0 0 0.5'/><limit lower='-1' upper='1' velocity='1' effort='1'/></joint></robot>", "x.urdf");
  const std::vector<double> q(other.joints().size(), 0.0);
  EXPECT_NEAR(other.linkPose(q, other.linkIndex("a")).translation().z(), 0.5, 1e-12);
  EXPECT_EQ(other.links()[static_cast<std::size_t>(other.linkIndex("base_link"))].parent, other.footprintLink());
}

TEST(BadInput, MalformedPrimitivesAreClearErrors) {
  auto message = [](const char* yaml) {
    try {
      PrimitiveLibrary::fromYaml(yaml, "bad.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message("primitives: [1, 2").find("bad.yaml"), std::string::npos);
  EXPECT_NE(message("nothing: 1").find("primitives"), std::string::npos);
  EXPECT_NE(message("primitives: {x: {role: gesture, tracks: [{effector: Leg, waypoints: [{t: 1, xyz: [0,0,0]}]}]}}")
                .find("x'.tracks[0].effector"), std::string::npos);
  EXPECT_NE(message("primitives: {x: {role: gesture, tracks: [{effector: LArm, waypoints: [{xyz: [0,0,0]}]}]}}")
                .find("needs t"), std::string::npos);
  EXPECT_NE(message("primitives: {x: {role: gesture, tracks: [{effector: LArm, waypoints: [{t: 1, xyz: [0,0]}]}]}}")
                .find("xyz"), std::string::npos);
  EXPECT_NE(message("primitives: {x: {role: dance, tracks: []}}").find("role"), std::string::npos);
  EXPECT_THROW(PrimitiveLibrary::fromFile("/nonexistent/primitives.yaml"), std::runtime_error);
}

TEST(World, BulletReportsContactsOnlyWhenTheRobotsTouch) {
  World apart(config(), model(), library());
  for (int i = 0; i < 10; ++i) apart.step();
  EXPECT_EQ(apart.contacts(), 0) << "1 m apart, nothing touches";
  SimConfig close = config();
  close.distance = 0.42;
  World w(close, model(), library());
  ASSERT_EQ(w.startPrimitive(0, "hug", 1, false), "");
  int most = 0;
  while (w.status(0).running) {
    w.step();
    most = std::max(most, w.contacts());
  }
  EXPECT_GT(most, 0) << "the hug's approach brings the demonstrator into the learner";
}

// The finding behind the rest posture in config/sim.yaml: from NAOqi's StandInit the thesis' hit is out of reach
// of a NAO V5 arm (it would have to fold tighter than the elbow allows), and the simulator says so.
TEST(Ik, ThesisHitIsUnreachableFromStandInit) {
  SimConfig c = config();
  c.rest_posture = {{"LShoulderPitch", 1.40}, {"LShoulderRoll", 0.25}, {"LElbowYaw", -1.39}, {"LElbowRoll", -1.00},
                    {"RShoulderPitch", 1.40}, {"RShoulderRoll", -0.25}, {"RElbowYaw", 1.39}, {"RElbowRoll", 1.00}};
  World w(c, model(), library());
  const std::string err = w.startPrimitive(0, "hit", 1, false);
  EXPECT_NE(err.find("waypoint 0 of track LArm"), std::string::npos) << err;
  EXPECT_NE(err.find("unreachable"), std::string::npos) << err;
}

TEST(World, CameraFramesComeAtTheCameraRate) {
  for (double rate : {30.0, 25.0}) {
    SimConfig c = config();
    c.camera_rate = rate;
    World w(c, model(), library());
    int frames = 0;
    for (int i = 0; i < 1200; ++i) {  // 10 s at 120 Hz
      w.step();
      frames += w.cameraDue() ? 1 : 0;
    }
    EXPECT_EQ(frames, static_cast<int>(rate * 10)) << rate << " Hz";
  }
}

// A user edits the primitives file while the simulator runs: a good edit is picked up, a malformed one is
// reported and the previous primitives stay in use.
TEST(BadInput, EditedPrimitivesFileIsReloadedOrRefused) {
  const std::string path = (std::filesystem::temp_directory_path() / "gl_test_primitives.yaml").string();
  auto write = [&](const std::string& text) {
    std::ofstream(path) << text;
  };
  write("primitives:\n  nod: {role: gesture, tracks: [{effector: LArm, waypoints: [{t: 0.5, xyz: [0, 0, 0.01]}]}]}\n");
  PrimitiveFile file(path);
  World w(config(), model(), file.library());
  EXPECT_EQ(w.startPrimitive(0, "nod", 1, false), "");
  runUntilIdle(w, 0);
  write("primitives:\n  nod: {role: gesture, tracks: [{effector: LArm, waypoints: [{t: 0.5, xyz: [0, 0, 0.01]}]}]}\n"
        "  shrug: {role: gesture, tracks: [{effector: LArm, waypoints: [{t: 0.4, xyz: [0, 0, 0.03]}]}]}\n");
  EXPECT_EQ(file.refresh(), "");
  w.setPrimitives(file.library());
  EXPECT_EQ(w.startPrimitive(0, "shrug", 1, false), "") << "the new gesture is there without a restart";
  runUntilIdle(w, 0);
  write("primitives:\n  nod: {role: gesture, tracks: [{effector: LArm, waypoints: [{t: 0.5, xyz: [0, 0]}]}]}\n");
  const std::string err = file.refresh();
  EXPECT_NE(err.find(path), std::string::npos) << err;
  EXPECT_NE(err.find("keeping the previous primitives"), std::string::npos) << err;
  w.setPrimitives(file.library());
  EXPECT_EQ(w.startPrimitive(0, "shrug", 1, false), "") << "still the previous library";
  std::filesystem::remove(path);
}

// The renderer caches the room behind a still camera; a cached frame must equal one rendered from scratch.
TEST(Rendering, CachedBackgroundGivesTheSameBytes) {
  World a(config(), model(), library()), b(config(), model(), library());
  std::vector<std::uint8_t> first(320 * 240 * 3), cached(320 * 240 * 3), fresh(320 * 240 * 3);
  a.renderCamera(1, first.data());
  for (World* w : {&a, &b}) {
    w->startPrimitive(0, "hit", 2, true);   // the demonstrator moves; the learner's camera stays still
    for (int i = 0; i < 150; ++i) w->step();
  }
  a.renderCamera(1, cached.data());
  b.renderCamera(1, fresh.data());
  EXPECT_FALSE(first == cached) << "the scene did change";
  EXPECT_TRUE(cached == fresh);
}

// The simulator nodelet renders both cameras at once, one per core: the images must be the very bytes (and tags)
// that one camera after the other gives, jitter and noise included, and a missing camera is skipped.
TEST(Rendering, BothCamerasAtOnceGiveTheSameBytesAsOneAfterTheOther) {
  SimConfig c = config();
  c.randomise = true;
  c.seed = 7;
  World a(c, model(), library()), b(c, model(), library());
  for (World* w : {&a, &b}) {
    w->startPrimitive(0, "hit", 2, true);
    w->startPrimitive(1, "hug_back", 3, true);
    for (int i = 0; i < 60; ++i) w->step();
  }
  const std::size_t n = 320 * 240;
  std::vector<std::uint8_t> one0(3 * n), one1(3 * n), both0(3 * n), both1(3 * n), only1(3 * n);
  std::vector<std::uint16_t> tags0(n), tags1(n), both_tags0(n), both_tags1(n);
  a.renderCamera(0, one0.data(), tags0.data());
  a.renderCamera(1, one1.data(), tags1.data());
  b.renderCameras({both0.data(), both1.data()}, {both_tags0.data(), both_tags1.data()});
  EXPECT_FALSE(one0 == one1) << "the two robots see different scenes";
  EXPECT_TRUE(one0 == both0) << "demonstrator's camera";
  EXPECT_TRUE(one1 == both1) << "learner's camera";
  EXPECT_TRUE(tags0 == both_tags0);
  EXPECT_TRUE(tags1 == both_tags1);
  b.renderCameras({nullptr, only1.data()});
  EXPECT_TRUE(only1 == both1) << "the learner's camera alone, same instant";
}
