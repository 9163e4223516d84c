#include "gesture_learning/common/copy_auditor.h"

#include <gtest/gtest.h>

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
