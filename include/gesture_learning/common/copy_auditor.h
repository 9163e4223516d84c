// CopyAuditor: the consumer side of the zero-copy proof, for any nodelet that receives images.
// Header-only and ROS-free; a nodelet turns its counts into a CopyStats message.
#pragma once

#include "gesture_learning/common/image_provenance.h"

#include <cstdint>
#include <string>

namespace gesture_learning::common {

struct CopyCounts {
  std::uint32_t received = 0;
  std::uint32_t zero_copy = 0;
  std::uint32_t copies = 0;
  std::uint32_t unknown = 0;
};

class CopyAuditor {
 public:
  explicit CopyAuditor(std::string topic) : topic_(std::move(topic)) {}

  // message: the received message object; pixels: the buffer the consumer will read.
  Provenance audit(std::uint32_t seq, const void* message, const void* pixels) {
    const Provenance p = ImageProvenance::instance().classify(topic_, seq, message, pixels);
    ++counts_.received;
    if (p == Provenance::ZeroCopy) ++counts_.zero_copy;
    else if (p == Provenance::Copied) ++counts_.copies;
    else ++counts_.unknown;
    return p;
  }

  const CopyCounts& counts() const { return counts_; }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  CopyCounts counts_;
};

}  // namespace gesture_learning::common
