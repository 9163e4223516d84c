#include "conversions.h"

#include <boost/make_shared.hpp>

namespace gesture_learning {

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

}  // namespace gesture_learning
