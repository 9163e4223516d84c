#include "gesture_learning/common/copy_auditor.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

using gesture_learning::common::CopyAuditor;
using gesture_learning::common::ImageProvenance;
using gesture_learning::common::Provenance;

TEST(ImageProvenance, SameObjectAndBufferIsZeroCopy) {
  ImageProvenance::instance().clear();
  std::vector<unsigned char> pixels(100);
  int message = 0;
  ImageProvenance::instance().registerPublished("/cam", 1, &message, pixels.data());
  EXPECT_EQ(ImageProvenance::instance().classify("/cam", 1, &message, pixels.data()), Provenance::ZeroCopy);
}

TEST(ImageProvenance, CopiedObjectOrBufferIsACopy) {
  ImageProvenance::instance().clear();
  std::vector<unsigned char> pixels(100), copied = pixels;
  int message = 0, other = 0;
  ImageProvenance::instance().registerPublished("/cam", 2, &message, pixels.data());
  EXPECT_EQ(ImageProvenance::instance().classify("/cam", 2, &other, pixels.data()), Provenance::Copied);
  EXPECT_EQ(ImageProvenance::instance().classify("/cam", 2, &message, copied.data()), Provenance::Copied);
}

TEST(ImageProvenance, UnregisteredTopicOrSeqIsUnknown) {
  ImageProvenance::instance().clear();
  int message = 0;
  ImageProvenance::instance().registerPublished("/cam", 3, &message, nullptr);
  EXPECT_EQ(ImageProvenance::instance().classify("/other", 3, &message, nullptr), Provenance::Unknown);
  EXPECT_EQ(ImageProvenance::instance().classify("/cam", 4, &message, nullptr), Provenance::Unknown);
}

TEST(CopyAuditor, CountsEachKind) {
  ImageProvenance::instance().clear();
  int a = 0, b = 0;
  ImageProvenance::instance().registerPublished("/cam", 1, &a, nullptr);
  ImageProvenance::instance().registerPublished("/cam", 2, &a, nullptr);
  CopyAuditor auditor("/cam");
  auditor.audit(1, &a, nullptr);
  auditor.audit(2, &b, nullptr);
  auditor.audit(9, &a, nullptr);
  EXPECT_EQ(auditor.counts().received, 3u);
  EXPECT_EQ(auditor.counts().zero_copy, 1u);
  EXPECT_EQ(auditor.counts().copies, 1u);
  EXPECT_EQ(auditor.counts().unknown, 1u);
}

TEST(Lockstep, NoConsumerMeansNoWait) {
  ImageProvenance::instance().clear();
  EXPECT_TRUE(ImageProvenance::instance().waitProcessed("/cam", 1, 0.0));
}

TEST(Lockstep, WaitsForEveryRegisteredConsumer) {
  auto& p = ImageProvenance::instance();
  p.clear();
  p.registerConsumer("/cam");
  p.registerConsumer("/cam");
  EXPECT_EQ(p.consumers("/cam"), 2);
  EXPECT_FALSE(p.waitProcessed("/cam", 5, 0.01));
  p.markProcessed("/cam", 5);
  EXPECT_FALSE(p.waitProcessed("/cam", 5, 0.01)) << "one of two consumers is not done";
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.markProcessed("/cam", 5);
  });
  EXPECT_TRUE(p.waitProcessed("/cam", 5, 2.0));
  late.join();
  EXPECT_FALSE(p.waitProcessed("/cam", 6, 0.01)) << "marks of frame 5 do not count for frame 6";
}

TEST(Lockstep, AConsumerThatLeavesReleasesTheProducer) {
  auto& p = ImageProvenance::instance();
  p.clear();
  p.registerConsumer("/cam");
  std::thread leaver([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.unregisterConsumer("/cam");
  });
  EXPECT_TRUE(p.waitProcessed("/cam", 1, 2.0));
  leaver.join();
}
