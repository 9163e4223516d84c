#include "gesture_learning/ros/msg_conversion.h"

#include <sensor_msgs/image_encodings.h>

#include <boost/make_shared.hpp>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace gesture_learning {

namespace enc = sensor_msgs::image_encodings;

ImageView viewImage(const sensor_msgs::ImageConstPtr& msg) {
  ImageView v;
  const std::string& e = msg->encoding;
  if (e == enc::RGB8 || e == enc::BGR8 || e == enc::MONO8 || e == enc::RGBA8 || e == enc::BGRA8) {
    v.image = cv_bridge::toCvShare(msg);  // the publisher's own buffer
    v.rgb = e == enc::RGB8 || e == enc::RGBA8;
  } else {
    v.image = cv_bridge::toCvShare(msg, enc::BGR8);  // converted: a copy, counted as one by the audit
  }
  return v;
}

sensor_msgs::ImagePtr toMonoImage(const cv::Mat& unit_values, const std_msgs::Header& header) {
  cv::Mat mono;
  unit_values.convertTo(mono, CV_8U, 255.0);
  return cv_bridge::CvImage(header, enc::MONO8, mono).toImageMsg();
}

common::FeatureGraph fromMsg(const FeatureGraph& msg) {
  common::FeatureGraph g;
  g.stamp = msg.header.stamp.toSec();
  g.image_seq = msg.image_seq;
  g.subject_found = msg.subject_found;
  g.head_size_px = msg.head_size_px;
  g.displacement_x = msg.displacement_x;
  g.displacement_y = msg.displacement_y;
  g.motion_energy = msg.motion_energy;
  g.vertices.reserve(msg.vertices.size());
  for (const auto& v : msg.vertices)
    g.vertices.push_back({static_cast<common::VertexKind>(v.kind), v.x, v.y, v.confidence, v.parent});
  g.edges.reserve(msg.edges.size());
  for (const auto& e : msg.edges) g.edges.push_back({e.source, e.target, e.length, e.angle});
  return g;
}

FeatureGraphPtr toMsg(const common::FeatureGraph& g, const std_msgs::Header& header) {
  auto msg = boost::make_shared<FeatureGraph>();
  msg->header = header;
  msg->image_seq = g.image_seq;
  msg->subject_found = g.subject_found;
  msg->head_size_px = g.head_size_px;
  msg->displacement_x = g.displacement_x;
  msg->displacement_y = g.displacement_y;
  msg->motion_energy = g.motion_energy;
  msg->vertices.resize(g.vertices.size());
  for (std::size_t i = 0; i < g.vertices.size(); ++i) {
    auto& v = msg->vertices[i];
    v.kind = static_cast<std::uint8_t>(g.vertices[i].kind);
    v.x = g.vertices[i].x;
    v.y = g.vertices[i].y;
    v.confidence = g.vertices[i].confidence;
    v.parent = static_cast<std::int16_t>(g.vertices[i].parent);
  }
  msg->edges.resize(g.edges.size());
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    auto& e = msg->edges[i];
    e.source = static_cast<std::uint16_t>(g.edges[i].source);
    e.target = static_cast<std::uint16_t>(g.edges[i].target);
    e.length = g.edges[i].length;
    e.angle = g.edges[i].angle;
  }
  return msg;
}

GestureSegmentPtr toMsg(const vision::SegmentEvent& e, const std_msgs::Header& header) {
  auto msg = boost::make_shared<GestureSegment>();
  msg->header = header;
  msg->header.stamp = ros::Time(e.stamp);
  msg->id = e.id;
  msg->phase = e.phase == vision::SegmentEvent::Phase::Started ? GestureSegment::STARTED : GestureSegment::ENDED;
  msg->source = e.source == vision::SegmentEvent::Source::Oracle ? GestureSegment::ORACLE : GestureSegment::MOTION;
  msg->start = ros::Time(e.start);
  msg->end = e.phase == vision::SegmentEvent::Phase::Ended ? ros::Time(e.end) : ros::Time();
  msg->frames = e.frames;
  msg->ground_truth = e.ground_truth;
  return msg;
}

FeedbackLightPtr toMsg(const vision::FeedbackLightReading& light, const std_msgs::Header& header) {
  auto msg = boost::make_shared<FeedbackLight>();
  msg->header = header;
  msg->colour = light.colour == vision::LedColour::Red     ? FeedbackLight::RED
                : light.colour == vision::LedColour::Green ? FeedbackLight::GREEN
                                                           : FeedbackLight::OFF;
  msg->confidence = static_cast<float>(light.confidence);
  msg->lit_fraction = static_cast<float>(light.lit_fraction);
  return msg;
}

CopyStatsPtr toMsg(const common::CopyCounts& c, const std::string& topic, const ros::Time& stamp) {
  auto stats = boost::make_shared<CopyStats>();
  stats->header.stamp = stamp;
  stats->topic = topic;
  stats->received = c.received;
  stats->zero_copy = c.zero_copy;
  stats->copies = c.copies;
  stats->unknown = c.unknown;
  return stats;
}

}  // namespace gesture_learning

// --- sim part ---
namespace gesture_learning {

PrimitiveEventPtr toMsg(const sim::PrimitiveEventData& e) {
  auto msg = boost::make_shared<PrimitiveEvent>();
  msg->header.stamp = ros::Time(e.time);
  msg->robot = e.robot;
  msg->primitive = e.primitive;
  msg->phase = e.started ? PrimitiveEvent::STARTED : PrimitiveEvent::ENDED;
  msg->execution_id = e.execution_id;
  msg->seed = e.seed;
  msg->success = e.success;
  return msg;
}

LedStatePtr toLedMsg(const std::string& robot, sim::LedColour colour, double until, double now) {
  auto msg = boost::make_shared<LedState>();
  msg->header.stamp = ros::Time(now);
  msg->robot = robot;
  msg->colour = static_cast<std::uint8_t>(colour);
  msg->until = until > 0 ? ros::Time(until) : ros::Time(0);
  return msg;
}

sensor_msgs::CameraInfoPtr toCameraInfo(const sim::PinholeCamera& c, const std_msgs::Header& header) {
  auto info = boost::make_shared<sensor_msgs::CameraInfo>();
  info->header = header;
  info->width = static_cast<std::uint32_t>(c.width);
  info->height = static_cast<std::uint32_t>(c.height);
  info->distortion_model = "plumb_bob";
  info->D.assign(5, 0.0);  // the simulated camera is an ideal pinhole
  info->K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  info->R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info->P = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  return info;
}

bool fromMsg(std::uint8_t colour, sim::LedColour& out) {
  if (colour > LedState::WHITE) return false;
  out = static_cast<sim::LedColour>(colour);
  return true;
}

sensor_msgs::JointStatePtr toJointState(const std::vector<std::string>& names, const std::vector<double>& positions,
                                        const ros::Time& stamp) {
  if (names.size() != positions.size())
    throw std::invalid_argument("joint state: " + std::to_string(names.size()) + " names for " +
                                std::to_string(positions.size()) + " positions");
  auto js = boost::make_shared<sensor_msgs::JointState>();
  js->header.stamp = stamp;
  js->name = names;
  js->position = positions;
  return js;
}

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& t) {
  geometry_msgs::Transform m;
  m.translation.x = t.translation().x();
  m.translation.y = t.translation().y();
  m.translation.z = t.translation().z();
  const Eigen::Quaterniond q(t.linear());
  m.rotation.x = q.x();
  m.rotation.y = q.y();
  m.rotation.z = q.z();
  m.rotation.w = q.w();
  return m;
}

trajectory_msgs::JointTrajectory toMsg(const sim::JointTrajectory& trajectory, const ros::Time& start) {
  trajectory_msgs::JointTrajectory m;
  m.header.stamp = start;
  m.joint_names = trajectory.joint_names;
  for (const sim::TrajectoryPoint& p : trajectory.points) {
    if (p.positions.size() != m.joint_names.size() || (!p.velocities.empty() && p.velocities.size() != m.joint_names.size()))
      throw std::invalid_argument("joint trajectory of '" + trajectory.primitive + "': a point at t=" +
                                  std::to_string(p.time) + " s has not one value per joint");
    trajectory_msgs::JointTrajectoryPoint q;
    q.positions = p.positions;
    q.velocities = p.velocities;
    q.time_from_start = ros::Duration(p.time);
    m.points.push_back(std::move(q));
  }
  return m;
}

sim::JointTrajectory fromMsg(const trajectory_msgs::JointTrajectory& msg) {
  sim::JointTrajectory t;
  t.joint_names = msg.joint_names;
  for (const auto& p : msg.points) {
    sim::TrajectoryPoint q;
    q.time = p.time_from_start.toSec();
    q.positions = p.positions;
    q.velocities = p.velocities;
    t.points.push_back(std::move(q));
  }
  return t;
}

robot::JointSample fromMsg(const sensor_msgs::JointState& msg) {
  robot::JointSample s;
  s.time = msg.header.stamp.toSec();
  s.names = msg.name;
  s.positions = msg.position;
  return s;
}

visualization_msgs::Marker toLedMarker(sim::LedColour colour, const std::string& head_frame, int id,
                                       const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.stamp = stamp;
  m.header.frame_id = head_frame;
  m.ns = "leds";
  m.id = id;
  m.type = visualization_msgs::Marker::SPHERE;
  m.pose.position.z = 0.16;
  m.pose.orientation.w = 1;
  m.scale.x = m.scale.y = m.scale.z = 0.05;
  const Eigen::Vector3f rgb = colour == sim::LedColour::Off ? Eigen::Vector3f(0.3f, 0.3f, 0.3f) : sim::ledRgb(colour);
  m.color.r = rgb.x(), m.color.g = rgb.y(), m.color.b = rgb.z(), m.color.a = 1.0;
  return m;
}

}  // namespace gesture_learning

// --- recognition part ---
namespace gesture_learning {

GestureClassificationPtr toMsg(const GestureSegment& segment, const recognition::Classification* result,
                               const std::string& error, const std::vector<std::string>& class_names) {
  auto msg = boost::make_shared<GestureClassification>();
  msg->header.frame_id = segment.header.frame_id;
  msg->segment = segment;
  msg->class_names = class_names;
  if (!result) {
    msg->valid = false;
    msg->error = error;
    return msg;
  }
  msg->valid = true;
  msg->label = result->label;
  msg->confidence = static_cast<float>(result->confidence);
  msg->class_names = result->class_names;
  msg->probabilities.assign(result->probabilities.begin(), result->probabilities.end());
  return msg;
}

visualization_msgs::MarkerPtr toGestureMarker(const GestureClassification& c, const GestureMarkerStyle& style) {
  auto m = boost::make_shared<visualization_msgs::Marker>();
  m->header.frame_id = style.frame;
  m->header.stamp = ros::Time(0);  // latest transform: the marker follows the robot
  m->ns = "gesture";
  m->id = 0;
  m->type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  m->action = visualization_msgs::Marker::ADD;
  m->pose.position.z = style.height;
  m->pose.orientation.w = 1.0;
  m->scale.z = style.text_size;
  m->color.a = 1.0;
  std::ostringstream s;
  if (c.valid) {
    s << c.label << " " << std::fixed << std::setprecision(0) << 100.0 * c.confidence << " %";
    m->color.r = 0.2f, m->color.g = 1.0f, m->color.b = 0.2f;
  } else {
    s << "? (cannot classify)";
    m->color.r = 1.0f, m->color.g = 0.3f, m->color.b = 0.3f;
  }
  m->text = s.str();
  m->lifetime = ros::Duration(style.lifetime);
  return m;
}

}  // namespace gesture_learning
