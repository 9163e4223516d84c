#include "gesture_learning/recognition/synthetic.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace gesture_learning::recognition {
namespace {

using common::FeatureEdge;
using common::FeatureGraph;
using common::FeatureVertex;
using common::VertexKind;

constexpr double kPi = 3.14159265358979323846;

void addEdge(FeatureGraph& g, int s, int t) {
  const double dx = g.vertices[t].x - g.vertices[s].x, dy = g.vertices[t].y - g.vertices[s].y;
  g.edges.push_back({s, t, static_cast<float>(std::hypot(dx, dy)), static_cast<float>(std::atan2(dy, dx))});
}

// Recomputes every edge from the (possibly jittered) vertices.
void recomputeEdges(FeatureGraph& g) {
  for (auto& e : g.edges) {
    const double dx = g.vertices[e.target].x - g.vertices[e.source].x;
    const double dy = g.vertices[e.target].y - g.vertices[e.source].y;
    e.length = static_cast<float>(std::hypot(dx, dy));
    e.angle = static_cast<float>(std::atan2(dy, dx));
  }
}

}  // namespace

FeatureGraph syntheticFrame(double lu, double lf, double ru, double rf, double stamp) {
  FeatureGraph g;
  g.stamp = stamp;
  g.subject_found = true;
  g.head_size_px = 40.f;
  const auto add = [&](VertexKind k, double x, double y, int parent = -1) {
    g.vertices.push_back({k, static_cast<float>(x), static_cast<float>(y), 1.f, parent});
    return static_cast<int>(g.vertices.size()) - 1;
  };
  const double upper = 0.9, fore = 0.8;
  const int head = add(VertexKind::Head, 0.0, 1.6);
  const int torso = add(VertexKind::Torso, 0.0, 0.0);
  // Observer's view: the subject's left side appears on the observer's right (x > 0).
  const int ls = add(VertexKind::LeftShoulder, 0.6, 0.9);
  const int rs = add(VertexKind::RightShoulder, -0.6, 0.9);
  const int le = add(VertexKind::LeftElbow, 0.6 + upper * std::cos(lu), 0.9 + upper * std::sin(lu));
  const int re = add(VertexKind::RightElbow, -0.6 - upper * std::cos(ru), 0.9 + upper * std::sin(ru));
  const int lh = add(VertexKind::LeftHand, g.vertices[le].x + fore * std::cos(lf), g.vertices[le].y + fore * std::sin(lf));
  const int rh = add(VertexKind::RightHand, g.vertices[re].x - fore * std::cos(rf), g.vertices[re].y + fore * std::sin(rf));
  for (int h : {lh, rh}) {
    const double hx = g.vertices[h].x, hy = g.vertices[h].y;
    add(VertexKind::Detail, hx + 0.1, hy + 0.15, h);
    add(VertexKind::Detail, hx - 0.1, hy + 0.12, h);
  }
  addEdge(g, head, torso);
  addEdge(g, torso, ls);
  addEdge(g, torso, rs);
  addEdge(g, ls, le);
  addEdge(g, rs, re);
  addEdge(g, le, lh);
  addEdge(g, re, rh);
  return g;
}

common::FeatureGraphSequence syntheticGesture(const std::string& gesture, int frames, double noise,
                                              std::uint32_t seed, double start_stamp) {
  if (gesture != "hit" && gesture != "hug" && gesture != "wave" && gesture != "still")
    throw std::invalid_argument("syntheticGesture: unknown gesture '" + gesture + "' (hit, hug, wave, still)");
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, noise > 0 ? noise : 1.0);
  common::FeatureGraphSequence seq;
  const double down = -kPi / 2;
  for (int i = 0; i < frames; ++i) {
    const double t = frames > 1 ? static_cast<double>(i) / (frames - 1) : 0.0;
    double lu = down, lf = down, ru = down, rf = down;
    if (gesture == "hit") {
      // Fast rise in the first 40 % (sqrt profile), then held up and forward: not symmetric in time.
      const double r = std::sqrt(std::min(1.0, t / 0.4));
      ru = down + r * (kPi / 2 + 1.0);
      rf = down + r * (kPi / 2 + 1.2);
    } else if (gesture == "hug") {
      const double r = std::sin(kPi * t);  // out and back
      lu = ru = down + r * (kPi / 2);
      lf = lu + r * 0.6;
      rf = ru + r * 0.6;
    } else if (gesture == "wave") {
      ru = 0.3;
      rf = kPi / 2 + 0.6 * std::sin(4 * kPi * t);
    }
    FeatureGraph g = syntheticFrame(lu, lf, ru, rf, start_stamp + i / 30.0);
    if (noise > 0) {
      for (auto& v : g.vertices) {
        v.x += static_cast<float>(jitter(rng));
        v.y += static_cast<float>(jitter(rng));
      }
      recomputeEdges(g);
    }
    seq.push_back(std::move(g));
  }
  return seq;
}

}  // namespace gesture_learning::recognition
