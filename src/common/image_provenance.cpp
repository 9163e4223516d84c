#include "gesture_learning/common/image_provenance.h"

#include <array>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <unordered_map>

namespace gesture_learning::common {

namespace {
// Enough history for a consumer that lags a few seconds behind a 30 Hz producer.
constexpr std::size_t kHistory = 256;

struct Record {
  std::uint32_t seq = 0;
  const void* message = nullptr;
  const void* pixels = nullptr;
  bool used = false;
};
}  // namespace

struct Processed {
  std::uint32_t seq = 0;
  int marks = 0;
};

struct ImageProvenance::Impl {
  mutable std::mutex mutex;
  mutable std::condition_variable marked;
  std::unordered_map<std::string, std::array<Record, kHistory>> topics;
  std::unordered_map<std::string, int> consumers;
  std::unordered_map<std::string, std::array<Processed, kHistory>> processed;
};

ImageProvenance& ImageProvenance::instance() {
  static ImageProvenance registry;
  return registry;
}

ImageProvenance::Impl& ImageProvenance::impl() const {
  static Impl state;
  return state;
}

void ImageProvenance::registerPublished(const std::string& topic, std::uint32_t seq, const void* message,
                                        const void* pixels) {
  Impl& s = impl();
  std::lock_guard<std::mutex> lock(s.mutex);
  Record& r = s.topics[topic][seq % kHistory];
  r = Record{seq, message, pixels, true};
}

Provenance ImageProvenance::classify(const std::string& topic, std::uint32_t seq, const void* message,
                                     const void* pixels) const {
  Impl& s = impl();
  std::lock_guard<std::mutex> lock(s.mutex);
  auto it = s.topics.find(topic);
  if (it == s.topics.end()) return Provenance::Unknown;
  const Record& r = it->second[seq % kHistory];
  if (!r.used || r.seq != seq) return Provenance::Unknown;
  return (r.message == message && r.pixels == pixels) ? Provenance::ZeroCopy : Provenance::Copied;
}

void ImageProvenance::clear() {
  Impl& s = impl();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.topics.clear();
  s.consumers.clear();
  s.processed.clear();
}

void ImageProvenance::registerConsumer(const std::string& topic) {
  Impl& s = impl();
  std::lock_guard<std::mutex> lock(s.mutex);
  ++s.consumers[topic];
}

void ImageProvenance::unregisterConsumer(const std::string& topic) {
  Impl& s = impl();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    auto it = s.consumers.find(topic);
    if (it != s.consumers.end() && --it->second <= 0) s.consumers.erase(it);
  }
  s.marked.notify_all();  // a producer waiting for the one who left must not wait for nothing
}

int ImageProvenance::consumers(const std::string& topic) const {
  Impl& s = impl();
  std::lock_guard<std::mutex> lock(s.mutex);
  auto it = s.consumers.find(topic);
  return it == s.consumers.end() ? 0 : it->second;
}

void ImageProvenance::markProcessed(const std::string& topic, std::uint32_t seq) {
  Impl& s = impl();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    Processed& p = s.processed[topic][seq % kHistory];
    if (p.seq != seq) p = Processed{seq, 0};
    ++p.marks;
  }
  s.marked.notify_all();
}

bool ImageProvenance::waitProcessed(const std::string& topic, std::uint32_t seq, double timeout_s) const {
  Impl& s = impl();
  std::unique_lock<std::mutex> lock(s.mutex);
  auto done = [&] {
    auto c = s.consumers.find(topic);
    if (c == s.consumers.end() || c->second <= 0) return true;
    auto p = s.processed.find(topic);
    if (p == s.processed.end()) return false;
    const Processed& e = p->second[seq % kHistory];
    return e.seq == seq && e.marks >= c->second;
  };
  return s.marked.wait_for(lock, std::chrono::duration<double>(timeout_s), done);
}

}  // namespace gesture_learning::common
