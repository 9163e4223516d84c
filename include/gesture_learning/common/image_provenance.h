// Image provenance: the proof that image hops between nodelets in one manager copy nothing.
//
// A producer registers every image message it publishes (the message object and its pixel buffer). A consumer
// in the same process asks whether the message it received is that very object with that very buffer: if the
// middleware serialised it, or the consumer copied the pixels, the addresses differ. ROS-free on purpose:
// it stores addresses only, so the core and its tests need no ROS.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gesture_learning::common {

enum class Provenance { ZeroCopy, Copied, Unknown };

class ImageProvenance {
 public:
  // The registry shared by every nodelet of the process (one per shared library instance).
  static ImageProvenance& instance();

  // Remembers that `message` with pixel buffer `pixels` was published on `topic` as number `seq`.
  void registerPublished(const std::string& topic, std::uint32_t seq, const void* message, const void* pixels);

  // Compares what a consumer holds with what was registered for (topic, seq).
  // `pixels` is the buffer the consumer works on (e.g. cv_bridge's image.data).
  Provenance classify(const std::string& topic, std::uint32_t seq, const void* message, const void* pixels) const;

  void clear();

  // Lockstep, so a producer never outruns the consumers of its process: a consumer that needs every frame
  // registers for the topic and marks each frame once it has finished with it; the producer waits for the marks
  // of the frame it just published before it moves its world on. Consumers in other processes do not take part.
  void registerConsumer(const std::string& topic);
  void unregisterConsumer(const std::string& topic);
  int consumers(const std::string& topic) const;
  void markProcessed(const std::string& topic, std::uint32_t seq);
  // True once every registered consumer marked (topic, seq) (at once when none is registered); false when
  // `timeout_s` (wall seconds) passed first.
  bool waitProcessed(const std::string& topic, std::uint32_t seq, double timeout_s) const;

 private:
  ImageProvenance() = default;
  struct Impl;
  Impl& impl() const;
};

}  // namespace gesture_learning::common
