// The feature graph of one frame (thesis §2.8.2), ROS-free: what perception produces and recognition consumes.
// Mirrors msg/FeatureGraph.msg field by field; src/nodelets/conversions.cpp converts between the two.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gesture_learning::common {

enum class VertexKind : std::uint8_t {
  Head = 0,
  Torso = 1,
  LeftShoulder = 2,
  RightShoulder = 3,
  LeftElbow = 4,
  RightElbow = 5,
  LeftHand = 6,
  RightHand = 7,
  Detail = 8,
};
constexpr int kVertexKinds = 9;

const char* vertexKindName(VertexKind kind);

struct FeatureVertex {
  VertexKind kind = VertexKind::Head;
  // Subject frame: origin at the torso centre at the gesture's start, x right, y up, unit = head height.
  float x = 0.f;
  float y = 0.f;
  float confidence = 0.f;  // 0..1
  int parent = -1;         // Detail: index of its hand vertex; else -1
};

struct FeatureEdge {
  int source = 0;
  int target = 0;
  float length = 0.f;  // head heights
  float angle = 0.f;   // radians in (-pi, pi], 0 = right, pi/2 = up
};

struct FeatureGraph {
  double stamp = 0.0;  // seconds
  std::uint32_t image_seq = 0;
  bool subject_found = false;
  std::vector<FeatureVertex> vertices;
  std::vector<FeatureEdge> edges;
  float head_size_px = 0.f;
  float displacement_x = 0.f;  // head heights since the gesture's start
  float displacement_y = 0.f;
  float motion_energy = 0.f;   // 0..1

  // Index of the first vertex of `kind`, or -1.
  int find(VertexKind kind) const {
    for (std::size_t i = 0; i < vertices.size(); ++i)
      if (vertices[i].kind == kind) return static_cast<int>(i);
    return -1;
  }
};

// The string of feature graphs of one gesture (thesis: SFG).
using FeatureGraphSequence = std::vector<FeatureGraph>;

}  // namespace gesture_learning::common
