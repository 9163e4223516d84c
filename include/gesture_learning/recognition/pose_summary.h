// The pose summary: where the arms are during a gesture, as a few numbers the classifier sees beside the detector
// outputs. The affinity matrix keeps how a pose changes over time but not where the body is, so mirror gestures
// (point left / right) and reactions that raise, hold and lower the arms to different places (block / hug back)
// give nearly the same matrix. For each of `time_bins` equal stretches of the segment, the summary holds the mean
// (x, y) of each listed vertex over the frames where it is present (subject frame, head heights; (0, 0) when absent
// throughout) and, with `spread`, their standard deviations: how far the vertex travels inside the stretch (a quick
// raise that holds vs a slower, higher one; a wave). Same definition as gesture_learning/pose_summary.py; the
// contract is docs/MODEL_FORMATS.md.
#pragma once

#include "gesture_learning/common/feature_graph.h"

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace gesture_learning::recognition {

// At most this many time bins, in model files as in settings (gesture_learning.pose_summary.MAX_TIME_BINS).
constexpr int kMaxTimeBins = 100;

struct PoseSummary {
  int time_bins = 0;                          // 0: no summary (the thesis' classifier inputs)
  std::vector<common::VertexKind> vertices;   // body kinds only (not Detail)
  bool spread = false;                        // also the standard deviations (absent in older models: false)

  int meansSize() const { return time_bins * static_cast<int>(vertices.size()) * 2; }  // where the spreads start
  int size() const { return meansSize() * (spread ? 2 : 1); }
};

// The body vertex kind called `name` (as vertexKindName), or false when there is none (Detail is not a body kind).
bool bodyVertexKind(const std::string& name, common::VertexKind* kind);

// encoded: N x kSequenceColumns CV_32F from encodeSequence(). Bin b covers frames [lo, hi) with lo = b * N / B and
// hi = max(lo + 1, (b + 1) * N / B) (integer division), so a segment shorter than B frames repeats frames.
// Result: size() values: the means bin-major, then vertex, then x and y; with spread, the population standard
// deviations after them in the same order. Throws InputError on an empty or narrow matrix.
Eigen::VectorXd poseSummary(const cv::Mat& encoded, const PoseSummary& spec);

}  // namespace gesture_learning::recognition
