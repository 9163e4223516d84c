// Decision barrier: the closed loop's nodes act at simulated times the simulator has not passed yet.
//
// A pending decision is something a node owes before the simulated clock may go past `due`: the learner's answer
// to a gesture it was shown, the demonstrator's to a reaction, a client's to the end of its primitive. The node
// answers by sending its commands (goals, LED changes with start_at >= due) and then answering the decision; the
// simulator does not step to the step nearest `due` while it is pending. So the simulated time at which a node's
// command takes effect depends on simulated events only, never on how fast the node's process ran: the same seed
// gives the same run on an idle or a loaded machine (docs/SIMULATOR.md, "Decisions").
//
// ROS-free and in-process on purpose, like ImageProvenance: a producer in the simulator's process (perception)
// opens a decision synchronously, inside the lockstep, before the simulator can step past it; the simulator
// nodelet serves the answers that arrive over ROS. Nothing is held until the simulator configures the barrier.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace gesture_learning::common {

struct PendingDecision {
  std::string key;
  double due = 0;     // simulated s
};

class DecisionBarrier {
 public:
  // The barrier shared by every nodelet of the process.
  static DecisionBarrier& instance();

  // Turns the barrier on (`margin`: simulated s from an observation's stamp to the due time of the decision it
  // opens; at least the time the simulator may run ahead of its in-process consumers) or off (margin <= 0: every
  // open() is ignored, wait() never waits). Clears every pending decision.
  void configure(double margin);
  bool enabled() const;
  double margin() const;

  // A decision owed for an observation stamped `stamp` (due at stamp + margin); ignored while disabled.
  void observe(const std::string& key, double stamp);
  // A decision due at `due` (simulated s); ignored while disabled. Opening a pending key again moves its due.
  void open(const std::string& key, double due);
  // Answers a pending decision; false when `key` is not pending (answered already, or never opened).
  bool answer(const std::string& key);

  // The pending decisions due before `before` (simulated s), earliest first.
  std::vector<PendingDecision> dueBefore(double before) const;
  std::vector<PendingDecision> pending() const;
  // Waits until no decision is due before `before`, or `timeout_s` (wall) passed, or `stop` returns true (checked
  // every 50 ms); true when none is due. `on_change` is called (without the lock) with the blocking decisions
  // each time they change while waiting.
  template <class Stop, class OnChange>
  bool wait(double before, double timeout_s, Stop stop, OnChange on_change);
  // Forgets every pending decision due before `before` (the simulator gave up waiting for them); returns them.
  std::vector<PendingDecision> drop(double before);

  // The key of the decision a segment opens: one definition, mirrored in gesture_learning.ros.decisions.
  static std::string segmentKey(const std::string& frame_id, std::uint32_t segment_id);

 private:
  DecisionBarrier() = default;
  bool waitChanged(std::uint64_t version, double timeout_s) const;   // false on timeout
  std::uint64_t version() const;
  struct Impl;
  Impl& impl() const;
};

template <class Stop, class OnChange>
bool DecisionBarrier::wait(double before, double timeout_s, Stop stop, OnChange on_change) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                             std::chrono::duration<double>(timeout_s));
  std::vector<PendingDecision> last;
  bool first = true;
  while (true) {
    const std::uint64_t v = version();
    std::vector<PendingDecision> due = dueBefore(before);
    if (due.empty()) return true;
    bool changed = first || due.size() != last.size();
    for (std::size_t i = 0; !changed && i < due.size(); ++i) changed = due[i].key != last[i].key;
    if (changed) on_change(due);
    first = false;
    last = std::move(due);
    if (stop() || std::chrono::steady_clock::now() >= deadline) return false;
    waitChanged(v, 0.05);
  }
}

}  // namespace gesture_learning::common
