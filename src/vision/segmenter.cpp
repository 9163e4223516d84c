#include "gesture_learning/vision/segmenter.h"

#include <algorithm>

namespace gesture_learning::vision {

MotionSegmenter::MotionSegmenter(SegmenterOptions options)
    : options_(std::move(options)), median_(options_.energy_statistic == "median") {}

void MotionSegmenter::setOptions(SegmenterOptions options) {
  options_ = std::move(options);
  median_ = options_.energy_statistic == "median";
}

void MotionSegmenter::reset() {
  window_.clear();
  window_sum_ = 0;
  rise_ = -1;
  state_ = State::Idle;
  frames_ = frames_at_last_active_ = 0;
}

std::optional<SegmentEvent> MotionSegmenter::update(double stamp, double raw_energy) {
  const SegmenterOptions& o = options_;
  // Median (or mean) over the window. Its delay (about half the window) is taken out of the reported onset; the
  // end is not backdated: a motion ending in a slow return to rest keeps moving a little after the statistic falls
  // below the low threshold, which the window's lag roughly makes up for.
  window_.emplace_back(stamp, raw_energy);
  window_sum_ += raw_energy;
  while (window_.size() > 1 && window_.front().first <= stamp - o.energy_window_s) {
    window_sum_ -= window_.front().second;
    window_.pop_front();
  }
  double energy = window_sum_ / window_.size();
  if (median_ && window_.size() > 2) {
    // A handful of values (0.3 s at 30 Hz): a copy and nth_element cost less than keeping an order statistic tree.
    sorted_.clear();
    for (const auto& v : window_) sorted_.push_back(v.second);
    const std::size_t mid = sorted_.size() / 2;
    std::nth_element(sorted_.begin(), sorted_.begin() + mid, sorted_.end());
    energy = sorted_[mid];
    if (sorted_.size() % 2 == 0) energy = 0.5 * (energy + *std::max_element(sorted_.begin(), sorted_.begin() + mid));
  }
  const double delay = window_.size() > 1 ? 0.5 * (stamp - window_.front().first) : 0.0;
  auto event = [&](SegmentEvent::Phase phase, double end, std::uint32_t frames) {
    SegmentEvent e;
    e.phase = phase;
    e.source = SegmentEvent::Source::Motion;
    e.id = next_id_;
    e.stamp = stamp;
    e.start = onset_;
    e.end = end;
    e.frames = frames;
    return e;
  };
  switch (state_) {
    case State::Idle:
      if (energy < o.stop_threshold) rise_ = -1;
      else if (rise_ < 0) rise_ = stamp;  // first frame of this excursion above the low threshold
      if (energy >= o.start_threshold) {
        state_ = State::Candidate;
        onset_ = (rise_ >= 0 ? rise_ : stamp) - delay;  // the motion began when it left the still band
        last_active_ = stamp;
        frames_ = frames_at_last_active_ = 1;
      }
      return std::nullopt;
    case State::Candidate:
      ++frames_;
      if (energy >= o.stop_threshold) {
        last_active_ = stamp;
        frames_at_last_active_ = frames_;
      } else if (stamp - last_active_ >= o.min_pause_s) {
        state_ = State::Idle;  // it stopped before it lasted long enough: not a gesture
        rise_ = -1;
        return std::nullopt;
      }
      if (last_active_ - onset_ >= o.min_gesture_s) {
        state_ = State::Active;
        return event(SegmentEvent::Phase::Started, 0.0, 0);
      }
      return std::nullopt;
    case State::Active:
      ++frames_;
      if (energy >= o.stop_threshold) {
        last_active_ = stamp;
        frames_at_last_active_ = frames_;
      }
      if (stamp - last_active_ >= o.min_pause_s || stamp - onset_ >= o.max_gesture_s) {
        const bool timeout = stamp - last_active_ < o.min_pause_s;
        auto e = event(SegmentEvent::Phase::Ended, timeout ? stamp : last_active_,
                       timeout ? frames_ : frames_at_last_active_);
        state_ = State::Idle;
        rise_ = -1;
        ++next_id_;
        return e;
      }
      return std::nullopt;
  }
  return std::nullopt;
}

void OracleSegmenter::addEvent(const std::string& robot, const std::string& primitive, bool started, double stamp) {
  if (!robot_.empty() && robot != robot_) return;
  pending_.push_back({primitive, started, stamp});
}

std::vector<SegmentEvent> OracleSegmenter::update(double stamp) {
  std::vector<SegmentEvent> out;
  if (active_) ++frames_;
  while (!pending_.empty() && pending_.front().stamp <= stamp) {
    const Pending p = pending_.front();
    pending_.pop_front();
    SegmentEvent e;
    e.source = SegmentEvent::Source::Oracle;
    e.stamp = stamp;
    e.ground_truth = p.primitive;
    if (p.started) {
      if (active_) continue;  // a second start without an end: keep the first
      active_ = true;
      onset_ = p.stamp;
      primitive_ = p.primitive;
      frames_ = 1;
      e.phase = SegmentEvent::Phase::Started;
      e.id = next_id_;
      e.start = p.stamp;
    } else {
      if (!active_) continue;  // an end without a start (started before we listened)
      active_ = false;
      e.phase = SegmentEvent::Phase::Ended;
      e.id = next_id_++;
      e.start = onset_;
      e.end = p.stamp;
      e.frames = frames_;
      e.ground_truth = primitive_;
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace gesture_learning::vision
