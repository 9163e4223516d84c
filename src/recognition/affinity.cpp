#include "gesture_learning/recognition/affinity.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

namespace gesture_learning::recognition {
namespace {

using common::FeatureGraph;
using common::VertexKind;

constexpr int kBodyKinds = 8;  // HEAD .. RIGHT_HAND; DETAIL is matched separately
constexpr int kMaxDetails = 8;  // upper bound of max_details_per_hand (the matching is exact: 2^n states)
constexpr double kPi = 3.14159265358979323846;

struct Point {
  double x = 0, y = 0;
};

// One frame reduced to what the distance compares, so the N^2/2 comparisons of a matrix are tight loops.
struct FrameFeatures {
  std::uint32_t has = 0;  // bit k: a vertex of kind k is present
  std::array<Point, kBodyKinds> pos{};
  // Edges between body parts, keyed by (min kind, max kind): index lo * 8 + hi, bit `key` of edges.
  std::uint64_t edges = 0;
  std::array<double, kBodyKinds * kBodyKinds> length{};
  std::array<double, kBodyKinds * kBodyKinds> angle{};  // direction from the lower to the higher kind
  // DETAIL vertices in 3 groups: attached to the left hand, to the right hand, unattached. Positions relative to
  // their hand (the shape of the hand, not where it is: the hand's own position is already compared).
  std::array<std::vector<Point>, 3> details;
};

double wrapAngle(double a) {
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

FrameFeatures reduce(const FeatureGraph& g, const AffinityParams& p) {
  FrameFeatures f;
  for (const auto& v : g.vertices) {
    const int k = static_cast<int>(v.kind);
    if (k < kBodyKinds && !(f.has >> k & 1u)) {  // the first vertex of a kind counts, as FeatureGraph::find
      f.has |= 1u << k;
      f.pos[k] = {v.x, v.y};
    }
  }
  for (const auto& e : g.edges) {
    int ka = static_cast<int>(g.vertices[e.source].kind), kb = static_cast<int>(g.vertices[e.target].kind);
    if (ka >= kBodyKinds || kb >= kBodyKinds) continue;  // edges to details: the detail vertices carry that
    double angle = wrapAngle(e.angle);  // the message promises (-pi, pi]; do not rely on it
    if (ka > kb) {
      std::swap(ka, kb);
      angle = wrapAngle(angle + kPi);
    }
    const int key = ka * kBodyKinds + kb;
    if (f.edges >> key & 1u) continue;
    f.edges |= std::uint64_t{1} << key;
    f.length[key] = e.length;
    f.angle[key] = angle;
  }
  // Details per group, most confident first, at most max_details_per_hand each.
  std::array<std::vector<std::pair<float, Point>>, 3> grouped;
  for (const auto& v : g.vertices) {
    if (v.kind != VertexKind::Detail) continue;
    int group = 2;
    Point rel{v.x, v.y};
    if (v.parent >= 0 && v.parent < static_cast<int>(g.vertices.size())) {
      const auto& hand = g.vertices[v.parent];
      if (hand.kind == VertexKind::LeftHand || hand.kind == VertexKind::RightHand) {
        group = hand.kind == VertexKind::LeftHand ? 0 : 1;
        rel = {v.x - hand.x, v.y - hand.y};
      }
    }
    grouped[group].push_back({v.confidence, rel});
  }
  for (int gi = 0; gi < 3; ++gi) {
    auto& list = grouped[gi];
    std::stable_sort(list.begin(), list.end(), [](const auto& l, const auto& r) { return l.first > r.first; });
    const std::size_t n = std::min<std::size_t>(
        list.size(), static_cast<std::size_t>(std::clamp(p.max_details_per_hand, 0, kMaxDetails)));
    for (std::size_t i = 0; i < n; ++i) f.details[gi].push_back(list[i].second);
  }
  return f;
}

double dist(const Point& a, const Point& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

// Minimum cost of matching two small point sets: a matched pair costs position_weight * distance, an unmatched
// point missing_vertex_cost. Exact (dynamic programme over subsets of b), so the result is symmetric in a and b.
double matchDetails(const std::vector<Point>& a, const std::vector<Point>& b, const AffinityParams& p) {
  const std::size_t n = a.size(), m = b.size();
  if (n == 0 || m == 0) return p.missing_vertex_cost * static_cast<double>(n + m);
  // Fixed-size tables (no allocation in the N^2 loop): m <= kMaxDetails is guaranteed by reduce().
  const std::size_t masks = std::size_t{1} << m;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, std::size_t{1} << kMaxDetails> dp, next;
  std::fill(dp.begin(), dp.begin() + masks, inf);
  dp[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(next.begin(), next.begin() + masks, inf);
    for (std::size_t mask = 0; mask < masks; ++mask) {
      if (dp[mask] == inf) continue;
      next[mask] = std::min(next[mask], dp[mask] + p.missing_vertex_cost);  // a[i] unmatched
      for (std::size_t j = 0; j < m; ++j) {
        if (mask & (std::size_t{1} << j)) continue;
        const std::size_t to = mask | (std::size_t{1} << j);
        next[to] = std::min(next[to], dp[mask] + p.position_weight * dist(a[i], b[j]));
      }
    }
    std::copy(next.begin(), next.begin() + masks, dp.begin());
  }
  double best = inf;
  for (std::size_t mask = 0; mask < masks; ++mask) {
    if (dp[mask] == inf) continue;
    const int matched = __builtin_popcountll(mask);
    best = std::min(best, dp[mask] + p.missing_vertex_cost * static_cast<double>(m - matched));
  }
  return best;
}

double distance(const FrameFeatures& a, const FrameFeatures& b, const AffinityParams& p) {
  // Elements present in one frame only cost their missing cost; elements present in both are compared.
  const std::uint32_t both = a.has & b.has, one = a.has ^ b.has;
  const std::uint64_t both_e = a.edges & b.edges, one_e = a.edges ^ b.edges;
  double cost = p.missing_vertex_cost * __builtin_popcount(one) + p.missing_edge_cost * __builtin_popcountll(one_e);
  double terms = __builtin_popcount(both | one) + __builtin_popcountll(both_e | one_e);
  for (std::uint32_t m = both; m; m &= m - 1) {
    const int k = __builtin_ctz(m);
    cost += p.position_weight * dist(a.pos[k], b.pos[k]);
  }
  for (std::uint64_t m = both_e; m; m &= m - 1) {
    const int key = __builtin_ctzll(m);
    double da = std::fabs(a.angle[key] - b.angle[key]);
    if (da > kPi) da = 2 * kPi - da;  // both angles in (-pi, pi]: |difference| < 2 pi
    cost += p.length_weight * std::fabs(a.length[key] - b.length[key]) + p.angle_weight * da;
  }
  for (int gi = 0; gi < 3; ++gi) {
    const auto& da = a.details[gi];
    const auto& db = b.details[gi];
    if (da.empty() && db.empty()) continue;
    cost += p.detail_weight * matchDetails(da, db, p);
    terms += p.detail_weight * static_cast<double>(std::max(da.size(), db.size()));
  }
  return terms > 0 ? cost / terms : 0.0;
}

bool finite(float v) { return std::isfinite(v); }

}  // namespace

void validateGraph(const FeatureGraph& g, const std::string& where) {
  const int nv = static_cast<int>(g.vertices.size());
  for (int i = 0; i < nv; ++i) {
    const auto& v = g.vertices[i];
    const auto bad = [&](const char* field, double value) {
      std::ostringstream s;
      s << where << ", vertex " << i << " (" << common::vertexKindName(v.kind) << "): " << field << " is " << value;
      throw InputError(s.str());
    };
    if (static_cast<int>(v.kind) >= common::kVertexKinds) {
      std::ostringstream s;
      s << where << ", vertex " << i << ": unknown kind " << static_cast<int>(v.kind);
      throw InputError(s.str());
    }
    if (!finite(v.x)) bad("x", v.x);
    if (!finite(v.y)) bad("y", v.y);
    if (!finite(v.confidence)) bad("confidence", v.confidence);
  }
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const auto& e = g.edges[i];
    std::ostringstream s;
    s << where << ", edge " << i << ": ";
    if (e.source < 0 || e.source >= nv || e.target < 0 || e.target >= nv) {
      s << "vertex index " << e.source << " -> " << e.target << " out of range (graph has " << nv << " vertices)";
      throw InputError(s.str());
    }
    if (!finite(e.length)) {
      s << "length is " << e.length;
      throw InputError(s.str());
    }
    if (!finite(e.angle)) {
      s << "angle is " << e.angle;
      throw InputError(s.str());
    }
  }
}

double frameDistance(const FeatureGraph& a, const FeatureGraph& b, const AffinityParams& p) {
  validateGraph(a, "first graph");
  validateGraph(b, "second graph");
  return distance(reduce(a, p), reduce(b, p), p);
}

double similarity(double d, const AffinityParams& p) { return d <= p.threshold ? std::exp(-d / p.sigma) : 0.0; }

cv::Mat affinityMatrix(const common::FeatureGraphSequence& sequence, const AffinityParams& p) {
  if (sequence.empty()) throw InputError("the segment holds no feature graphs (empty segment)");
  const int n = static_cast<int>(sequence.size());
  std::vector<FrameFeatures> frames;
  frames.reserve(n);
  for (int i = 0; i < n; ++i) {
    validateGraph(sequence[i], "frame " + std::to_string(i));
    frames.push_back(reduce(sequence[i], p));
  }
  cv::Mat m(n, n, CV_32F);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      const float s = static_cast<float>(similarity(distance(frames[i], frames[j], p), p));
      m.at<float>(i, j) = s;
      m.at<float>(j, i) = s;  // the distance is symmetric; computing one half makes the matrix exactly so
    }
  }
  return m;
}

cv::Mat preprocess(const cv::Mat& affinity, int substrate_size, const Preprocessing& pre) {
  if (affinity.empty()) throw InputError("preprocess: the affinity matrix is empty");
  if (affinity.rows != affinity.cols || affinity.channels() != 1) {
    std::ostringstream s;
    s << "preprocess: the affinity matrix must be square and single-channel, got " << affinity.rows << " x "
      << affinity.cols << " with " << affinity.channels() << " channels";
    throw InputError(s.str());
  }
  if (substrate_size <= 0) throw InputError("preprocess: substrate size must be positive");
  cv::Mat m;
  affinity.convertTo(m, CV_32F);
  if (m.rows != substrate_size) {
    cv::Mat r;
    cv::resize(m, r, cv::Size(substrate_size, substrate_size), 0, 0, cv::INTER_AREA);
    m = r;
  } else {
    m = m.clone();
  }
  if (pre.normalisation == Normalisation::MinMax) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(m, &lo, &hi);
    // A range below kMinMaxEpsilon is rounding noise (INTER_AREA of a constant matrix is not exactly constant in
    // float): stretching it to [0, 1] would invent a pattern, so such a matrix counts as constant -> all zeros.
    const float flo = static_cast<float>(lo), range = static_cast<float>(hi - lo);
    const bool constant = !(range > kMinMaxEpsilon);
    for (int r = 0; r < m.rows; ++r) {
      float* row = m.ptr<float>(r);
      for (int c = 0; c < m.cols; ++c) row[c] = constant ? 0.f : (row[c] - flo) / range;
    }
  }
  return m;
}

}  // namespace gesture_learning::recognition
