#include "gesture_learning/common/decision_barrier.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>

namespace gesture_learning::common {

struct DecisionBarrier::Impl {
  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  double margin = 0;
  std::uint64_t version = 0;
  std::map<std::string, double> pending;   // key -> due
};

DecisionBarrier& DecisionBarrier::instance() {
  static DecisionBarrier barrier;
  return barrier;
}

DecisionBarrier::Impl& DecisionBarrier::impl() const {
  static Impl state;
  return state;
}

void DecisionBarrier::configure(double margin) {
  Impl& s = impl();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.margin = margin > 0 ? margin : 0;
    s.pending.clear();
    ++s.version;
  }
  s.changed.notify_all();
}

bool DecisionBarrier::enabled() const {
  std::lock_guard<std::mutex> lock(impl().mutex);
  return impl().margin > 0;
}

double DecisionBarrier::margin() const {
  std::lock_guard<std::mutex> lock(impl().mutex);
  return impl().margin;
}

void DecisionBarrier::observe(const std::string& key, double stamp) {
  Impl& s = impl();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (s.margin <= 0) return;
    s.pending[key] = stamp + s.margin;
    ++s.version;
  }
  s.changed.notify_all();
}

void DecisionBarrier::open(const std::string& key, double due) {
  Impl& s = impl();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (s.margin <= 0) return;
    s.pending[key] = due;
    ++s.version;
  }
  s.changed.notify_all();
}

bool DecisionBarrier::answer(const std::string& key) {
  Impl& s = impl();
  bool found = false;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    found = s.pending.erase(key) > 0;
    ++s.version;
  }
  s.changed.notify_all();
  return found;
}

namespace {
std::vector<PendingDecision> sorted(std::vector<PendingDecision> v) {
  std::sort(v.begin(), v.end(), [](const PendingDecision& a, const PendingDecision& b) {
    return a.due < b.due || (a.due == b.due && a.key < b.key);
  });
  return v;
}
}  // namespace

std::vector<PendingDecision> DecisionBarrier::dueBefore(double before) const {
  std::lock_guard<std::mutex> lock(impl().mutex);
  std::vector<PendingDecision> out;
  for (const auto& [key, due] : impl().pending)
    if (due < before) out.push_back({key, due});
  return sorted(std::move(out));
}

std::vector<PendingDecision> DecisionBarrier::pending() const {
  std::lock_guard<std::mutex> lock(impl().mutex);
  std::vector<PendingDecision> out;
  for (const auto& [key, due] : impl().pending) out.push_back({key, due});
  return sorted(std::move(out));
}

std::vector<PendingDecision> DecisionBarrier::drop(double before) {
  Impl& s = impl();
  std::vector<PendingDecision> out;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    for (auto it = s.pending.begin(); it != s.pending.end();) {
      if (it->second < before) {
        out.push_back({it->first, it->second});
        it = s.pending.erase(it);
      } else {
        ++it;
      }
    }
    ++s.version;
  }
  s.changed.notify_all();
  return sorted(std::move(out));
}

std::uint64_t DecisionBarrier::version() const {
  std::lock_guard<std::mutex> lock(impl().mutex);
  return impl().version;
}

bool DecisionBarrier::waitChanged(std::uint64_t version, double timeout_s) const {
  Impl& s = impl();
  std::unique_lock<std::mutex> lock(s.mutex);
  return s.changed.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return s.version != version; });
}

std::string DecisionBarrier::segmentKey(const std::string& frame_id, std::uint32_t segment_id) {
  return frame_id + "/segment/" + std::to_string(segment_id);
}

}  // namespace gesture_learning::common
