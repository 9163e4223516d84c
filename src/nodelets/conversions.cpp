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

}  // namespace gesture_learning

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

}  // namespace gesture_learning
