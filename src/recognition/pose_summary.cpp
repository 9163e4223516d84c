#include "gesture_learning/recognition/pose_summary.h"

#include "gesture_learning/recognition/affinity.h"
#include "gesture_learning/recognition/sequences.h"

#include <algorithm>
#include <cmath>

namespace gesture_learning::recognition {
namespace {
constexpr int kBodyKinds = 8;               // Head .. RightHand: the kinds with columns 3k, 3k + 1, 3k + 2
constexpr float kPresentThreshold = 0.5f;   // the encoding writes 1 for present, 0 for absent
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
  const int means = spec.time_bins * static_cast<int>(spec.vertices.size()) * 2;  // the spreads start there
  int at = 0;
  for (int b = 0; b < spec.time_bins; ++b) {
    const int lo = b * n / spec.time_bins;
    const int hi = std::max(lo + 1, (b + 1) * n / spec.time_bins);
    for (const common::VertexKind kind : spec.vertices) {
      const int k = static_cast<int>(kind);
      double sx = 0, sy = 0, sxx = 0, syy = 0;
      int present = 0;
      for (int r = lo; r < hi; ++r) {
        const float* row = encoded.ptr<float>(r);
        if (row[3 * k] <= kPresentThreshold) continue;
        sx += row[3 * k + 1];
        sy += row[3 * k + 2];
        ++present;
      }
      const double mx = present ? sx / present : 0.0, my = present ? sy / present : 0.0;
      if (spec.spread) {  // two passes, as numpy's std: no cancellation in E[x^2] - E[x]^2
        for (int r = lo; r < hi; ++r) {
          const float* row = encoded.ptr<float>(r);
          if (row[3 * k] <= kPresentThreshold) continue;
          sxx += (row[3 * k + 1] - mx) * (row[3 * k + 1] - mx);
          syy += (row[3 * k + 2] - my) * (row[3 * k + 2] - my);
        }
        out[means + at] = present ? std::sqrt(sxx / present) : 0.0;
        out[means + at + 1] = present ? std::sqrt(syy / present) : 0.0;
      }
      out[at++] = mx;
      out[at++] = my;
    }
  }
  return out;
}

}  // namespace gesture_learning::recognition
