#include "gesture_learning/recognition/pose_summary.h"

#include "gesture_learning/recognition/affinity.h"
#include "gesture_learning/recognition/sequences.h"

#include <algorithm>
#include <cmath>

namespace gesture_learning::recognition {
namespace {
constexpr int kBodyKinds = 8;               // Head .. RightHand: the kinds with columns 3k, 3k + 1, 3k + 2
constexpr float kPresentThreshold = 0.5f;   // the encoding writes 1 for present, 0 for absent

// Mean and population standard deviation of vertex kind k's x and y over the frames [lo, hi) where it is present;
// all 0 when it is present in none. Two passes, as numpy's std: no cancellation in E[x^2] - E[x]^2.
struct Moments {
  double mean_x = 0, mean_y = 0, sd_x = 0, sd_y = 0;
};

Moments vertexMoments(const cv::Mat& encoded, int lo, int hi, int k) {
  Moments m;
  int present = 0;
  for (int r = lo; r < hi; ++r) {
    const float* row = encoded.ptr<float>(r);
    if (row[3 * k] <= kPresentThreshold) continue;
    m.mean_x += row[3 * k + 1];
    m.mean_y += row[3 * k + 2];
    ++present;
  }
  if (!present) return m;
  m.mean_x /= present;
  m.mean_y /= present;
  for (int r = lo; r < hi; ++r) {
    const float* row = encoded.ptr<float>(r);
    if (row[3 * k] <= kPresentThreshold) continue;
    m.sd_x += (row[3 * k + 1] - m.mean_x) * (row[3 * k + 1] - m.mean_x);
    m.sd_y += (row[3 * k + 2] - m.mean_y) * (row[3 * k + 2] - m.mean_y);
  }
  m.sd_x = std::sqrt(m.sd_x / present);
  m.sd_y = std::sqrt(m.sd_y / present);
  return m;
}
}  // namespace

bool bodyVertexKind(const std::string& name, common::VertexKind* kind) {
  for (int k = 0; k < kBodyKinds; ++k) {
    if (name == common::vertexKindName(static_cast<common::VertexKind>(k))) {
      *kind = static_cast<common::VertexKind>(k);
      return true;
    }
  }
  return false;
}

Eigen::VectorXd poseSummary(const cv::Mat& encoded, const PoseSummary& spec) {
  if (encoded.empty() || encoded.type() != CV_32F || encoded.cols < 3 * kBodyKinds)
    throw InputError("pose summary: expected a non-empty encoded sequence (frames x " +
                     std::to_string(kSequenceColumns) + " floats)");
  const int n = encoded.rows;
  Eigen::VectorXd out(spec.size());
  const int spreads = spec.meansSize();
  int at = 0;
  for (int b = 0; b < spec.time_bins; ++b) {
    const int lo = b * n / spec.time_bins;
    const int hi = std::max(lo + 1, (b + 1) * n / spec.time_bins);
    for (const common::VertexKind kind : spec.vertices) {
      const Moments m = vertexMoments(encoded, lo, hi, static_cast<int>(kind));
      if (spec.spread) {
        out[spreads + at] = m.sd_x;
        out[spreads + at + 1] = m.sd_y;
      }
      out[at++] = m.mean_x;
      out[at++] = m.mean_y;
    }
  }
  return out;
}

}  // namespace gesture_learning::recognition
