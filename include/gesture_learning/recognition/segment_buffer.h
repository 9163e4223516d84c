// Which feature graphs belong to a gesture segment: one rule for the Recognition nodelet (live stream) and the
// extraction tool (a whole recorded stream), so both cut the same frames: start <= stamp <= end to within 1 us
// (inSegment).
#pragma once

#include "gesture_learning/common/feature_graph.h"
#include "gesture_learning/recognition/sequences.h"

#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace gesture_learning::recognition {

// start <= stamp <= end, to within kSameInstantNs. The same instant reaches the cut as different doubles — a bag's
// ros::Time (sec + nsec), a video's frame number / fps, a CSV boundary printed in decimal — and an inclusive
// comparison of raw doubles then keeps a boundary frame from one source and drops it from the other (measured: 17
// of 40 segments one frame apart). Stamps within 1 us are one instant: that absorbs float error and boundaries
// printed with 7 or more decimals, and can never take in another frame (frames are > 1 ms apart at any camera
// rate). Compared in integer nanoseconds, ros::Time's own resolution.
constexpr std::int64_t kSameInstantNs = 1000;
inline std::int64_t stampNs(double seconds) { return std::llround(seconds * 1e9); }
inline bool inSegment(double stamp, double start, double end) {
  const std::int64_t t = stampNs(stamp);
  return t >= stampNs(start) - kSameInstantNs && t <= stampNs(end) + kSameInstantNs;
}

// The graphs of `stream` (in time order) inSegment(start, end).
common::FeatureGraphSequence selectSegment(const common::FeatureGraphSequence& stream, double start, double end);

// A rolling buffer of the newest feature graphs of one stream.
class SegmentBuffer {
 public:
  explicit SegmentBuffer(double keep_seconds) : keep_seconds_(keep_seconds) {}
  // Appends a graph and drops those older than keep_seconds before it. A graph older than the newest one means
  // the stream restarted (bag loop, simulator reset): the buffer is cleared first and false is returned.
  bool add(common::FeatureGraph graph);
  // True when a graph at or after `end` has arrived: every graph of a segment ending at `end` is in.
  bool covers(double end) const {
    return !graphs_.empty() && stampNs(graphs_.back().stamp) >= stampNs(end) - kSameInstantNs;
  }
  common::FeatureGraphSequence take(double start, double end) const;
  std::size_t size() const { return graphs_.size(); }
  double newest() const { return graphs_.empty() ? 0.0 : graphs_.back().stamp; }

 private:
  double keep_seconds_;
  std::deque<common::FeatureGraph> graphs_;
};

// One gesture of a recorded stream, as the extraction tool gets it from the segmentation (or the oracle).
struct SegmentSpan {
  double start = 0, end = 0;  // seconds, same clock as the feature graphs' stamps
  std::string stem, label, split;
};

// Cuts a recorded stream into labelled sequences for writeAffinityDataset. Throws InputError naming the stem when a
// span is reversed or holds no feature graph.
std::vector<LabelledSequence> cutSegments(const common::FeatureGraphSequence& stream,
                                          const std::vector<SegmentSpan>& spans);

}  // namespace gesture_learning::recognition
