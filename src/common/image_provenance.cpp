#include "gesture_learning/common/image_provenance.h"

#include <array>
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

struct ImageProvenance::Impl {
  mutable std::mutex mutex;
  std::unordered_map<std::string, std::array<Record, kHistory>> topics;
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
}

}  // namespace gesture_learning::common
