#include "gesture_learning/recognition/segment_buffer.h"

#include <algorithm>

namespace gesture_learning::recognition {

common::FeatureGraphSequence selectSegment(const common::FeatureGraphSequence& stream, double start, double end) {
  common::FeatureGraphSequence out;
  for (const auto& g : stream)
    if (inSegment(g.stamp, start, end)) out.push_back(g);
  return out;
}

bool SegmentBuffer::add(common::FeatureGraph graph) {
  bool in_order = true;
  if (!graphs_.empty() && graph.stamp < graphs_.back().stamp) {
    graphs_.clear();
    in_order = false;
  }
  graphs_.push_back(std::move(graph));
  const double newest = graphs_.back().stamp;
  while (!graphs_.empty() && newest - graphs_.front().stamp > keep_seconds_) graphs_.pop_front();
  return in_order;
}

common::FeatureGraphSequence SegmentBuffer::take(double start, double end) const {
  common::FeatureGraphSequence out;
  // The buffer is in time order: skip to the first graph at or after start.
  auto it = std::lower_bound(graphs_.begin(), graphs_.end(), stampNs(start) - kSameInstantNs,
                             [](const common::FeatureGraph& g, std::int64_t t) { return stampNs(g.stamp) < t; });
  for (; it != graphs_.end() && inSegment(it->stamp, start, end); ++it) out.push_back(*it);
  return out;
}

std::vector<LabelledSequence> cutSegments(const common::FeatureGraphSequence& stream,
                                          const std::vector<SegmentSpan>& spans) {
  std::vector<LabelledSequence> out;
  for (const auto& s : spans) {
    if (s.end < s.start) throw InputError("segment '" + s.stem + "': end is before start");
    LabelledSequence l{s.stem, s.label, s.split, selectSegment(stream, s.start, s.end)};
    if (l.graphs.empty())
      throw InputError("segment '" + s.stem + "' [" + std::to_string(s.start) + ", " + std::to_string(s.end) +
                       "] holds no feature graph (empty segment)");
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace gesture_learning::recognition
