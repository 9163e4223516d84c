// The affinity matrix of one gesture (thesis §2.8.3): how similar every frame's feature graph is to every other's.
//
// frameDistance() compares two feature graphs element by element, matched by vertex kind (a body part is the same
// part in both frames); DETAIL vertices, which have no identity of their own, are matched per hand by an optimal
// assignment. similarity() turns the distance into (0, 1] and rejects (0) pairs beyond a threshold. The matrix of
// N frames is symmetric N x N with ones on the diagonal; preprocess() resizes it to the detectors' S x S input and
// normalises it exactly as the model file says (docs/MODEL_FORMATS.md), so training and use agree.
#pragma once

#include "gesture_learning/common/feature_graph.h"

#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>

namespace gesture_learning::recognition {

// Bad input to the recognition core (empty segment, NaN coordinate, wrong matrix size, ...). The message says
// what and where (frame index, vertex index, field).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Constants of the frame distance and the similarity; loaded from config/recognition.yaml (`affinity:`).
struct AffinityParams {
  double position_weight = 1.0;       // per head height of vertex displacement
  double length_weight = 1.0;         // per head height of edge-length difference
  double angle_weight = 0.5;          // per radian of edge-angle difference (wrapped to [0, pi])
  double missing_vertex_cost = 1.0;   // a vertex kind seen in one frame only (head heights, before weighting)
  double missing_edge_cost = 1.0;     // an edge (by its end kinds) seen in one frame only
  double detail_weight = 0.5;         // weight of a DETAIL vertex's cost relative to a body-part vertex
  int max_details_per_hand = 8;       // details beyond this (lowest confidence first) are ignored: bounds the matching
  double sigma = 0.1;                 // similarity = exp(-distance / sigma)
  double threshold = 0.3;             // distance above which a pair is dissimilar: similarity 0
};

// Throws InputError when a coordinate, length or angle is not finite, or an edge/parent index is out of range.
// `where` prefixes the message (e.g. "frame 3").
void validateGraph(const common::FeatureGraph& graph, const std::string& where);

// Mean cost per compared element (vertex kinds present in either frame, DETAIL vertices, edges keyed by the
// kinds of their ends); 0 for identical graphs and for two empty graphs. Symmetric: d(a, b) == d(b, a).
double frameDistance(const common::FeatureGraph& a, const common::FeatureGraph& b, const AffinityParams& p);

// exp(-distance / sigma) when distance <= threshold, else 0.
double similarity(double distance, const AffinityParams& p);

// N x N CV_32F, entry (i, j) = similarity(frameDistance(seq[i], seq[j])). Validates every frame first.
// Throws InputError on an empty sequence or a bad frame.
cv::Mat affinityMatrix(const common::FeatureGraphSequence& sequence, const AffinityParams& p);

enum class Normalisation { None, MinMax };

// minmax: a matrix whose max - min is at most this counts as constant and becomes all zeros (docs/MODEL_FORMATS.md).
constexpr float kMinMaxEpsilon = 1e-6f;

// The preprocessing a detector bank was evolved with (detectors.yaml `preprocessing`).
struct Preprocessing {
  bool resize_inter_area = true;  // the only resize the format knows; false never occurs in version 1
  Normalisation normalisation = Normalisation::MinMax;
};

// N x N -> S x S (cv::INTER_AREA; skipped when N == S), then the normalisation: minmax maps to [0, 1] per matrix,
// a (numerically) constant matrix becomes all zeros. Returns CV_32F. Throws InputError on an empty or non-square matrix.
cv::Mat preprocess(const cv::Mat& affinity, int substrate_size, const Preprocessing& pre);

}  // namespace gesture_learning::recognition
