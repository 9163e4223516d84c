// Gesture segmentation: where a gesture starts and ends in a camera stream. The original had none.
//  - MotionSegmenter: from the subject's motion energy, with hysteresis (a higher threshold to start than to
//    stay), a minimum gesture duration and a minimum pause that ends a gesture; times come from frame stamps, so
//    the result does not depend on the frame rate.
//  - OracleSegmenter: the simulator's ground-truth primitive events instead (ablation only).
#pragma once

#include "gesture_learning/vision/options.h"

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace gesture_learning::vision {

struct SegmentEvent {
  enum class Phase : std::uint8_t { Started = 0, Ended = 1 };
  enum class Source : std::uint8_t { Motion = 0, Oracle = 1 };
  Phase phase = Phase::Started;
  Source source = Source::Motion;
  std::uint32_t id = 0;    // from 1; a Started and its Ended share it
  double stamp = 0;        // frame at which the decision was taken, seconds
  double start = 0, end = 0;
  std::uint32_t frames = 0;
  std::string ground_truth;  // oracle: primitive name
};

class MotionSegmenter {
 public:
  explicit MotionSegmenter(SegmenterOptions options);
  std::optional<SegmentEvent> update(double stamp, double energy);
  bool inGesture() const { return state_ == State::Active; }
  bool moving() const { return state_ != State::Idle; }  // a candidate or a confirmed gesture
  double onset() const { return onset_; }
  void reset();
  // New thresholds and windows between two frames; a gesture under way goes on under them.
  void setOptions(SegmenterOptions options);

 private:
  enum class State { Idle, Candidate, Active };
  SegmenterOptions options_;
  bool median_;  // options_.energy_statistic == "median", decided once
  State state_ = State::Idle;
  double onset_ = 0, last_active_ = 0, rise_ = -1;
  std::uint32_t frames_ = 0, frames_at_last_active_ = 0, next_id_ = 1;
  std::deque<std::pair<double, double>> window_;  // (stamp, energy) of the averaging window
  double window_sum_ = 0;
  std::vector<double> sorted_;  // scratch for the window's median
};

class OracleSegmenter {
 public:
  explicit OracleSegmenter(std::string robot) : robot_(std::move(robot)) {}
  // A ground-truth PrimitiveEvent (started = true for STARTED). Events of other robots are ignored.
  void addEvent(const std::string& robot, const std::string& primitive, bool started, double stamp);
  // Events whose stamp is not after the frame's stamp, in order.
  std::vector<SegmentEvent> update(double stamp);
  bool inGesture() const { return active_; }
  double onset() const { return onset_; }

 private:
  struct Pending { std::string primitive; bool started; double stamp; };
  std::string robot_;
  std::deque<Pending> pending_;
  bool active_ = false;
  double onset_ = 0;
  std::string primitive_;
  std::uint32_t frames_ = 0, next_id_ = 1;
};

}  // namespace gesture_learning::vision
