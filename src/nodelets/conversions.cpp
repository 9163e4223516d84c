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
