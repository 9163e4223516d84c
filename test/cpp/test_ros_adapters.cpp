// The ROS-side library (include/gesture_learning/ros/) on its own, without a master: every message conversion the
// nodelets and extract_dataset share, the image views of every encoding the package accepts, the layering of a
// config file and <param>s (checked against what roslaunch gives the Perception nodelet), the wiring nodelets'
// settings and the package's paths.
#include "gesture_learning/ros/msg_conversion.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/ros/tool_perception.h"
#include "gesture_learning/ros/wiring_settings.h"
#include "gesture_learning/vision/options.h"
#include "temp_dir_test.h"

#include <sensor_msgs/image_encodings.h>

#include <gtest/gtest.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#ifndef GL_SOURCE_DIR
#error "GL_SOURCE_DIR must be the package's source folder"
#endif

namespace fs = std::filesystem;
namespace gl = gesture_learning;
namespace common = gesture_learning::common;
namespace enc = sensor_msgs::image_encodings;
namespace rec = gesture_learning::recognition;
namespace sim = gesture_learning::sim;
namespace vision = gesture_learning::vision;
using XmlRpc::XmlRpcValue;

namespace {

const std::string kSource = GL_SOURCE_DIR;

std_msgs::Header header(double stamp, const std::string& frame) {
  std_msgs::Header h;
  h.stamp = ros::Time(stamp);
  h.frame_id = frame;
  h.seq = 7;
  return h;
}

// ---------------------------------------------------------------- perception messages

TEST(MsgConversion, FeatureGraphRoundTrip) {
  common::FeatureGraph g;
  g.stamp = 12.5;
  g.image_seq = 42;
  g.subject_found = true;
  g.head_size_px = 31.5f;
  g.displacement_x = -0.25f;
  g.displacement_y = 0.5f;
  g.motion_energy = 0.0125f;
  g.vertices = {{common::VertexKind::Head, 0.f, 1.5f, 0.9f, -1},
                {common::VertexKind::RightHand, 1.25f, -0.5f, 0.75f, -1},
                {common::VertexKind::Detail, 1.5f, -0.25f, 0.5f, 1}};
  g.edges = {{0, 1, 2.0f, -0.75f}, {1, 2, 0.25f, 3.0f}};
  const gl::FeatureGraphPtr msg = gl::toMsg(g, header(99.0, "learner/CameraTop_optical_frame"));
  EXPECT_EQ(msg->header.frame_id, "learner/CameraTop_optical_frame");
  EXPECT_DOUBLE_EQ(msg->header.stamp.toSec(), 99.0);  // the image's stamp, not the graph's
  EXPECT_EQ(msg->vertices[2].kind, static_cast<std::uint8_t>(common::VertexKind::Detail));
  EXPECT_EQ(msg->vertices[2].parent, 1);
  EXPECT_EQ(msg->edges[1].target, 2);

  const common::FeatureGraph back = gl::fromMsg(*msg);
  EXPECT_DOUBLE_EQ(back.stamp, 99.0);
  EXPECT_EQ(back.image_seq, 42u);
  EXPECT_TRUE(back.subject_found);
  EXPECT_EQ(back.head_size_px, g.head_size_px);
  EXPECT_EQ(back.displacement_x, g.displacement_x);
  EXPECT_EQ(back.displacement_y, g.displacement_y);
  EXPECT_EQ(back.motion_energy, g.motion_energy);
  ASSERT_EQ(back.vertices.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.vertices[i].kind, g.vertices[i].kind) << i;
    EXPECT_EQ(back.vertices[i].x, g.vertices[i].x) << i;
    EXPECT_EQ(back.vertices[i].y, g.vertices[i].y) << i;
    EXPECT_EQ(back.vertices[i].confidence, g.vertices[i].confidence) << i;
    EXPECT_EQ(back.vertices[i].parent, g.vertices[i].parent) << i;
  }
  ASSERT_EQ(back.edges.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.edges[i].source, g.edges[i].source) << i;
    EXPECT_EQ(back.edges[i].target, g.edges[i].target) << i;
    EXPECT_EQ(back.edges[i].length, g.edges[i].length) << i;
    EXPECT_EQ(back.edges[i].angle, g.edges[i].angle) << i;
  }
}

TEST(MsgConversion, SegmentEvents) {
  vision::SegmentEvent e;
  e.phase = vision::SegmentEvent::Phase::Started;
  e.source = vision::SegmentEvent::Source::Motion;
  e.id = 3;
  e.stamp = 10.5;
  e.start = 10.0;
  e.end = 11.0;  // not yet meaningful: a started segment has no end
  e.frames = 15;
  gl::GestureSegmentPtr started = gl::toMsg(e, header(10.6, "cam"));
  EXPECT_EQ(started->phase, gl::GestureSegment::STARTED);
  EXPECT_EQ(started->source, gl::GestureSegment::MOTION);
  EXPECT_EQ(started->header.frame_id, "cam");
  EXPECT_DOUBLE_EQ(started->header.stamp.toSec(), 10.5);  // the decision's frame, not the image header's
  EXPECT_DOUBLE_EQ(started->start.toSec(), 10.0);
  EXPECT_TRUE(started->end.isZero());
  EXPECT_EQ(started->id, 3u);

  e.phase = vision::SegmentEvent::Phase::Ended;
  e.source = vision::SegmentEvent::Source::Oracle;
  e.ground_truth = "hug";
  gl::GestureSegmentPtr ended = gl::toMsg(e, header(11.1, "cam"));
  EXPECT_EQ(ended->phase, gl::GestureSegment::ENDED);
  EXPECT_EQ(ended->source, gl::GestureSegment::ORACLE);
  EXPECT_DOUBLE_EQ(ended->end.toSec(), 11.0);
  EXPECT_EQ(ended->frames, 15u);
  EXPECT_EQ(ended->ground_truth, "hug");
}

TEST(MsgConversion, FeedbackLightColours) {
  vision::FeedbackLightReading r;
  r.confidence = 0.75;
  r.lit_fraction = 0.125;
  const std::pair<vision::LedColour, std::uint8_t> cases[] = {{vision::LedColour::Red, gl::FeedbackLight::RED},
                                                              {vision::LedColour::Green, gl::FeedbackLight::GREEN},
                                                              {vision::LedColour::Off, gl::FeedbackLight::OFF}};
  for (const auto& [colour, expected] : cases) {
    r.colour = colour;
    const gl::FeedbackLightPtr m = gl::toMsg(r, header(3, "cam"));
    EXPECT_EQ(m->colour, expected);
    EXPECT_FLOAT_EQ(m->confidence, 0.75f);
    EXPECT_FLOAT_EQ(m->lit_fraction, 0.125f);
    EXPECT_EQ(m->header.frame_id, "cam");
  }
}

TEST(MsgConversion, CopyStats) {
  common::CopyCounts c;
  c.received = 10, c.zero_copy = 7, c.copies = 2, c.unknown = 1;
  const gl::CopyStatsPtr m = gl::toMsg(c, "/learner/camera/image_raw", ros::Time(4.25));
  EXPECT_EQ(m->topic, "/learner/camera/image_raw");
  EXPECT_DOUBLE_EQ(m->header.stamp.toSec(), 4.25);
  EXPECT_EQ(m->received, 10u);
  EXPECT_EQ(m->zero_copy, 7u);
  EXPECT_EQ(m->copies, 2u);
  EXPECT_EQ(m->unknown, 1u);
}

// ---------------------------------------------------------------- simulator messages

TEST(MsgConversion, PrimitiveEventAndLeds) {
  sim::PrimitiveEventData e;
  e.robot = "demonstrator", e.primitive = "wave", e.started = false, e.execution_id = 5, e.seed = 77;
  e.success = true, e.time = 20.5;
  const gl::PrimitiveEventPtr m = gl::toMsg(e);
  EXPECT_EQ(m->robot, "demonstrator");
  EXPECT_EQ(m->primitive, "wave");
  EXPECT_EQ(m->phase, gl::PrimitiveEvent::ENDED);
  EXPECT_EQ(m->execution_id, 5u);
  EXPECT_EQ(m->seed, 77u);
  EXPECT_TRUE(m->success);
  EXPECT_DOUBLE_EQ(m->header.stamp.toSec(), 20.5);

  const gl::LedStatePtr lit = gl::toLedMsg("learner", sim::LedColour::Green, 23.0, 21.0);
  EXPECT_EQ(lit->colour, gl::LedState::GREEN);
  EXPECT_DOUBLE_EQ(lit->until.toSec(), 23.0);
  EXPECT_DOUBLE_EQ(lit->header.stamp.toSec(), 21.0);
  EXPECT_TRUE(gl::toLedMsg("learner", sim::LedColour::Red, 0, 21.0)->until.isZero());  // lit until changed

  sim::LedColour colour = sim::LedColour::Off;
  EXPECT_TRUE(gl::fromMsg(gl::LedState::WHITE, colour));
  EXPECT_EQ(colour, sim::LedColour::White);
  EXPECT_FALSE(gl::fromMsg(gl::LedState::WHITE + 1, colour));
  EXPECT_EQ(colour, sim::LedColour::White);  // unchanged when refused
}

TEST(MsgConversion, CameraInfoIsTheIdealPinhole) {
  sim::PinholeCamera c;
  c.width = 320, c.height = 240, c.fx = 272.5f, c.fy = 270.0f, c.cx = 159.5f, c.cy = 119.5f;
  const sensor_msgs::CameraInfoPtr info = gl::toCameraInfo(c, header(1, "learner/CameraTop_optical_frame"));
  EXPECT_EQ(info->width, 320u);
  EXPECT_EQ(info->height, 240u);
  EXPECT_EQ(info->header.frame_id, "learner/CameraTop_optical_frame");
  EXPECT_EQ(info->distortion_model, "plumb_bob");
  ASSERT_EQ(info->D.size(), 5u);
  for (double d : info->D) EXPECT_EQ(d, 0.0);
  EXPECT_DOUBLE_EQ(info->K[0], 272.5);
  EXPECT_DOUBLE_EQ(info->K[2], 159.5);
  EXPECT_DOUBLE_EQ(info->K[4], 270.0);
  EXPECT_DOUBLE_EQ(info->K[5], 119.5);
  EXPECT_DOUBLE_EQ(info->K[8], 1.0);
  EXPECT_DOUBLE_EQ(info->P[0], 272.5);
  EXPECT_DOUBLE_EQ(info->P[3], 0.0);  // monocular: no baseline
  EXPECT_DOUBLE_EQ(info->P[10], 1.0);
  EXPECT_DOUBLE_EQ(info->R[0] + info->R[4] + info->R[8], 3.0);
}

TEST(MsgConversion, JointTrajectoryRoundTrip) {
  gesture_learning::sim::JointTrajectory t;
  t.primitive = "hit";
  t.joint_names = {"LShoulderPitch", "LElbowRoll"};
  t.points = {{0.0, {1.0, -0.5}, {0.0, 0.0}}, {0.25, {1.1, -0.7}, {}}};
  const trajectory_msgs::JointTrajectory m = gl::toMsg(t, ros::Time(5.0));
  EXPECT_EQ(m.header.stamp, ros::Time(5.0));
  EXPECT_EQ(m.joint_names, t.joint_names);
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_EQ(m.points[1].time_from_start, ros::Duration(0.25));
  EXPECT_TRUE(m.points[1].velocities.empty());
  const gesture_learning::sim::JointTrajectory back = gl::fromMsg(m);
  EXPECT_EQ(back.joint_names, t.joint_names);
  EXPECT_DOUBLE_EQ(back.points[1].time, 0.25);
  EXPECT_EQ(back.points[1].positions, t.points[1].positions);
  t.points[1].positions.pop_back();   // not one value per joint: refused, naming the primitive
  EXPECT_THROW(gl::toMsg(t), std::invalid_argument);
  sensor_msgs::JointState js;
  js.header.stamp = ros::Time(3.5);
  js.name = {"HeadYaw"};
  js.position = {0.25};
  const gesture_learning::robot::JointSample s = gl::fromMsg(js);
  EXPECT_DOUBLE_EQ(s.time, 3.5);
  EXPECT_EQ(s.names, js.name);
  EXPECT_EQ(s.positions, js.position);
}

TEST(MsgConversion, JointState) {
  const sensor_msgs::JointStatePtr js = gl::toJointState({"HeadYaw", "HeadPitch"}, {0.25, -0.5}, ros::Time(2.0));
  ASSERT_EQ(js->name.size(), 2u);
  EXPECT_EQ(js->name[1], "HeadPitch");
  EXPECT_EQ(js->position[1], -0.5);
  EXPECT_TRUE(js->velocity.empty());
  EXPECT_DOUBLE_EQ(js->header.stamp.toSec(), 2.0);
  EXPECT_THROW(gl::toJointState({"HeadYaw"}, {0.25, -0.5}, ros::Time(2.0)), std::invalid_argument);
}

TEST(MsgConversion, Transform) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(1.0, -2.0, 0.5));
  pose.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const geometry_msgs::Transform t = gl::toTransform(pose);
  EXPECT_DOUBLE_EQ(t.translation.x, 1.0);
  EXPECT_DOUBLE_EQ(t.translation.y, -2.0);
  EXPECT_DOUBLE_EQ(t.translation.z, 0.5);
  EXPECT_NEAR(t.rotation.z, std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(t.rotation.w, std::cos(M_PI / 4), 1e-12);
  EXPECT_NEAR(t.rotation.x, 0.0, 1e-12);
  EXPECT_NEAR(t.rotation.y, 0.0, 1e-12);
}

TEST(MsgConversion, LedMarker) {
  const visualization_msgs::Marker off = gl::toLedMarker(sim::LedColour::Off, "learner/Head", 1, ros::Time(5));
  EXPECT_EQ(off.header.frame_id, "learner/Head");
  EXPECT_EQ(off.id, 1);
  EXPECT_EQ(off.type, visualization_msgs::Marker::SPHERE);
  EXPECT_FLOAT_EQ(off.color.r, 0.3f);  // off is grey, still visible
  EXPECT_FLOAT_EQ(off.color.a, 1.0f);
  const visualization_msgs::Marker red = gl::toLedMarker(sim::LedColour::Red, "learner/Head", 1, ros::Time(5));
  const Eigen::Vector3f rgb = sim::ledRgb(sim::LedColour::Red);
  EXPECT_FLOAT_EQ(red.color.r, rgb.x());
  EXPECT_FLOAT_EQ(red.color.g, rgb.y());
  EXPECT_GT(red.color.r, red.color.g);
}

// ---------------------------------------------------------------- recognition messages

TEST(MsgConversion, ClassificationAndMarker) {
  gl::GestureSegment seg;
  seg.header.frame_id = "learner/CameraTop_optical_frame";
  seg.id = 9;
  rec::Classification r;
  r.label = "hug";
  r.confidence = 0.966;
  r.class_names = {"hit", "hug"};
  r.probabilities = {0.034, 0.966};
  const gl::GestureClassificationPtr ok = gl::toMsg(seg, &r, "", {"hit", "hug"});
  EXPECT_TRUE(ok->valid);
  EXPECT_EQ(ok->label, "hug");
  EXPECT_EQ(ok->segment.id, 9u);
  EXPECT_EQ(ok->header.frame_id, seg.header.frame_id);
  ASSERT_EQ(ok->probabilities.size(), 2u);
  EXPECT_FLOAT_EQ(ok->probabilities[1], 0.966f);

  const gl::GestureClassificationPtr bad = gl::toMsg(seg, nullptr, "no model", {"hit", "hug"});
  EXPECT_FALSE(bad->valid);
  EXPECT_EQ(bad->error, "no model");
  EXPECT_EQ(bad->class_names.size(), 2u);
  EXPECT_TRUE(bad->probabilities.empty());

  const gl::GestureMarkerStyle style{"demonstrator/base_footprint", 0.75, 0.08, 5.0};
  const visualization_msgs::MarkerPtr m = gl::toGestureMarker(*ok, style);
  EXPECT_EQ(m->text, "hug 97 %");
  EXPECT_EQ(m->header.frame_id, "demonstrator/base_footprint");
  EXPECT_TRUE(m->header.stamp.isZero());  // the latest transform
  EXPECT_DOUBLE_EQ(m->pose.position.z, 0.75);
  EXPECT_DOUBLE_EQ(m->scale.z, 0.08);
  EXPECT_DOUBLE_EQ(m->lifetime.toSec(), 5.0);
  EXPECT_GT(m->color.g, m->color.r);
  const visualization_msgs::MarkerPtr q = gl::toGestureMarker(*bad, style);
  EXPECT_EQ(q->text, "? (cannot classify)");
  EXPECT_GT(q->color.r, q->color.g);
}

// ---------------------------------------------------------------- image views

sensor_msgs::ImagePtr image(const std::string& encoding, int channels, int bytes_per_channel = 1) {
  auto m = boost::make_shared<sensor_msgs::Image>();
  m->width = 4, m->height = 3, m->encoding = encoding;
  m->step = static_cast<std::uint32_t>(4 * channels * bytes_per_channel);
  m->data.resize(m->step * m->height);
  for (std::size_t i = 0; i < m->data.size(); ++i) m->data[i] = static_cast<std::uint8_t>(i * 7);
  return m;
}

TEST(ImageView, TheEncodingsTheCoreReadsAreShared) {
  const std::pair<std::string, int> shared[] = {
      {enc::RGB8, 3}, {enc::BGR8, 3}, {enc::MONO8, 1}, {enc::RGBA8, 4}, {enc::BGRA8, 4}};
  for (const auto& [e, channels] : shared) {
    const sensor_msgs::ImagePtr m = image(e, channels);
    const gl::ImageView v = gl::viewImage(m);
    EXPECT_EQ(v.image->image.data, m->data.data()) << e;  // the publisher's own buffer
    EXPECT_EQ(v.image->image.channels(), channels) << e;
    EXPECT_EQ(v.rgb, e == enc::RGB8 || e == enc::RGBA8) << e;
  }
}

TEST(ImageView, OtherEncodingsAreConvertedToBgr8) {
  const std::tuple<std::string, int, int> converted[] = {{enc::MONO16, 1, 2}, {enc::BAYER_RGGB8, 1, 1},
                                                         {enc::YUV422, 2, 1}};
  for (const auto& [e, channels, bytes] : converted) {
    const sensor_msgs::ImagePtr m = image(e, channels, bytes);
    const gl::ImageView v = gl::viewImage(m);
    EXPECT_NE(v.image->image.data, m->data.data()) << e;
    EXPECT_EQ(v.image->encoding, enc::BGR8) << e;
    EXPECT_EQ(v.image->image.type(), CV_8UC3) << e;
    EXPECT_FALSE(v.rgb) << e;
  }
  EXPECT_THROW(gl::viewImage(image("no_such_encoding", 3)), cv_bridge::Exception);
}

TEST(ImageView, MonoImageOfUnitValues) {
  cv::Mat a = (cv::Mat_<float>(2, 2) << 0.f, 0.5f, 1.f, 0.25f);
  const sensor_msgs::ImagePtr m = gl::toMonoImage(a, header(1, "cam"));
  EXPECT_EQ(m->encoding, enc::MONO8);
  EXPECT_EQ(m->header.frame_id, "cam");
  ASSERT_EQ(m->data.size(), 4u);
  EXPECT_EQ(m->data[0], 0);
  EXPECT_EQ(m->data[1], 128);
  EXPECT_EQ(m->data[2], 255);
  EXPECT_EQ(m->data[3], 64);
}

// ---------------------------------------------------------------- parameters

using Layering = gesture_learning::test_util::TempDirTest;

TEST_F(Layering, ParamsOverTheFileOverTheDefaults) {
  const std::string file = write("p.yaml", "segmenter:\n  mode: oracle\n  start_threshold: 0.05\n");
  vision::PerceptionOptions o;
  common::SettingGroup g = vision::perceptionSettings(o);
  gl::readLayeredSettings(file, {{"segmenter/mode", XmlRpcValue(std::string("motion"))}}, "tool options", g);
  EXPECT_EQ(o.segmenter.mode, "motion");             // the <param> wins
  EXPECT_DOUBLE_EQ(o.segmenter.start_threshold, 0.05);  // the file's
  EXPECT_EQ(o.detector.type, vision::PerceptionOptions{}.detector.type);  // the declared default
}

TEST_F(Layering, ErrorsNameTheirLayer) {
  vision::PerceptionOptions o;
  common::SettingGroup g = vision::perceptionSettings(o);
  const std::string bad_file = write("bad.yaml", "segmenter:\n  mdoe: oracle\n");
  try {
    gl::readLayeredSettings(bad_file, {}, "tool options", g);
    FAIL() << "a misspelt key in the file was accepted";
  } catch (const common::SettingError& e) {
    EXPECT_NE(std::string(e.what()).find(bad_file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("segmenter/mdoe"), std::string::npos) << e.what();
  }
  try {
    gl::readLayeredSettings("", {{"detector/tpye", XmlRpcValue(std::string("haar"))}}, "tool options", g);
    FAIL() << "a misspelt override was accepted";
  } catch (const common::SettingError& e) {
    EXPECT_NE(std::string(e.what()).find("tool options"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("detector/tpye"), std::string::npos) << e.what();
  }
  EXPECT_THROW(gl::readLayeredSettings("", {{"segmenter/start_threshold", XmlRpcValue(true)}}, "tool options", g),
               common::SettingError);  // a bool for a number
  EXPECT_THROW(gl::readLayeredSettings((dir_ / "missing.yaml").string(), {}, "tool options", g),
               common::SettingError);
}

// Runs launch_nodelet_params.py (as test_settings_params does); the private parameters of the first nodelet.
gl::ParamLeaves launchedParams(const std::string& launch, const std::string& args) {
  const std::string cmd =
      "/usr/bin/python3 " + kSource + "/test/cpp/launch_nodelet_params.py " + kSource + "/" + launch + " " + args;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string xml;
  char buf[4096];
  for (std::size_t n; pipe && (n = fread(buf, 1, sizeof buf, pipe.get())) > 0;) xml.append(buf, n);
  XmlRpcValue v;
  int offset = static_cast<int>(xml.find("<value>"));
  gl::ParamLeaves leaves;
  if (offset < 0 || !v.fromXml(xml, &offset) || v.size() < 1) return leaves;
  for (auto& kv : v[0][2]) leaves.emplace_back(kv.first, kv.second);
  return leaves;
}

std::string table(vision::PerceptionOptions& o) { return common::settingsTable(vision::perceptionSettings(o)); }

TEST_F(Layering, TheToolsLayeringIsWhatPerceptionLaunchGivesTheNodelet) {
  // extract_dataset and perception_video (toolPerceptionOptions) layer config/perception.yaml and their flags as
  // perception.launch does; both must give the nodelet's settings exactly, with the launch file's defaults and
  // with every flag set.
  const std::string detector = kSource + "/models/nao_detector.yaml";
  struct Case {
    std::string launch_args;
    gl::ToolPerceptionArgs tool;
  };
  gl::ToolPerceptionArgs set_all;
  set_all.config = kSource + "/config/perception.yaml";
  set_all.detector = detector;
  set_all.detector_type = "haar";
  set_all.segmentation = "oracle";
  set_all.oracle_robot = "demonstrator";
  for (const Case& c : {Case{"manager:=/m", {}},
                        Case{"manager:=/m detector_type:=haar segmenter_mode:=oracle detector_file:=" + detector,
                             set_all}}) {
    gl::ParamLeaves launched = launchedParams("launch/perception.launch", c.launch_args);
    ASSERT_FALSE(launched.empty());
    if (c.tool.segmentation == "oracle")
      launched.emplace_back("segmenter/oracle_robot", XmlRpcValue(std::string("demonstrator")));
    vision::PerceptionOptions nodelet;
    common::SettingGroup ng = vision::perceptionSettings(nodelet);
    gl::readSettingsParams(launched, "launched", ng);
    vision::PerceptionOptions tool = gl::toolPerceptionOptions(c.tool, "tool");
    EXPECT_EQ(table(tool), table(nodelet)) << c.launch_args;
  }
  vision::PerceptionOptions defaults = gl::toolPerceptionOptions({}, "tool");
  EXPECT_EQ(defaults.detector.type, "hog_svm");
  EXPECT_EQ(defaults.segmenter.mode, "motion");
  EXPECT_EQ(std::filesystem::path(defaults.detector.hog_svm_file).filename(), "nao_detector.yaml");
}

TEST_F(Layering, TheToolsFlagsAreCheckedAndNamed) {
  gl::ToolPerceptionArgs a;
  EXPECT_TRUE(gl::parseToolPerceptionFlag("--detector-type", "haar", a));
  EXPECT_EQ(a.detector_type, "haar");
  EXPECT_FALSE(gl::parseToolPerceptionFlag("--out", "x", a));
  EXPECT_THROW(gl::parseToolPerceptionFlag("--segmentation", "oracel", a), std::invalid_argument);
  a.detector = (dir_ / "missing_detector.yaml").string();
  try {
    gl::toolPerceptionOptions(a, "tool");
    FAIL() << "a missing detector file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing_detector.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--detector"), std::string::npos) << e.what();
  }
  gl::ToolPerceptionArgs bad;
  bad.config = write("bad.yaml", "segmenter:\n  mdoe: oracle\n");
  try {
    gl::toolPerceptionOptions(bad, "perception_video");
    FAIL() << "a misspelt key was accepted";
  } catch (const common::SettingError& e) {
    EXPECT_NE(std::string(e.what()).find("segmenter/mdoe"), std::string::npos) << e.what();
  }
}

TEST(WiringSettings, DeclaredAndRangeChecked) {
  gl::TestPatternOptions o;
  common::SettingGroup g = gl::testPatternSettings(o);
  gl::readSettingsParams({{"rate", XmlRpcValue(15)}, {"width", XmlRpcValue(640)}}, "node", g);
  EXPECT_DOUBLE_EQ(o.rate, 15.0);  // an int for a double, as roslaunch types value="15"
  EXPECT_EQ(o.width, 640);
  EXPECT_EQ(o.height, gl::TestPatternOptions{}.height);
  EXPECT_THROW(gl::readSettingsParams({{"width", XmlRpcValue(0)}}, "node", g), common::SettingError);
  EXPECT_THROW(gl::readSettingsParams({{"rate", XmlRpcValue(-1.0)}}, "node", g), common::SettingError);
  EXPECT_THROW(gl::readSettingsParams({{"widht", XmlRpcValue(320)}}, "node", g), common::SettingError);
  gl::ImageCopyCheckOptions c;
  common::SettingGroup cg = gl::imageCopyCheckSettings(c);
  gl::readSettingsParams({{"copy_images", XmlRpcValue(true)}}, "node", cg);
  EXPECT_TRUE(c.copy_images);
  EXPECT_THROW(gl::readSettingsParams({{"copy_images", XmlRpcValue(1)}}, "node", cg), common::SettingError);
}

// ---------------------------------------------------------------- package paths

TEST(PackagePath, FoundWhereRosFindsThePackageAndNamedWhenNot) {
  const std::string p = gl::packagePath("config/perception.yaml");
  EXPECT_TRUE(fs::exists(p)) << p;
  const char* old = std::getenv("ROS_PACKAGE_PATH");
  const std::string saved = old ? old : "";
  ::setenv("ROS_PACKAGE_PATH", "/nonexistent_gl_test", 1);
  try {
    gl::packagePath("config/perception.yaml");
    ADD_FAILURE() << "found the package without ROS_PACKAGE_PATH";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("config/perception.yaml"), std::string::npos) << e.what();
  }
  if (old) ::setenv("ROS_PACKAGE_PATH", saved.c_str(), 1);
  else ::unsetenv("ROS_PACKAGE_PATH");
}

}  // namespace
