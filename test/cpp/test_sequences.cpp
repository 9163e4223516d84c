// Sequence encoding and files, the dataset-writing half of the extraction tool (deterministic), and the DTW 1-NN
// baseline against a hand-computed example.
#include "gesture_learning/common/dataset.h"
#include "gesture_learning/recognition/segment_buffer.h"
#include "gesture_learning/recognition/sequences.h"
#include "gesture_learning/recognition/synthetic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

namespace rec = gesture_learning::recognition;
namespace fs = std::filesystem;
namespace common = gesture_learning::common;
using gesture_learning::common::DatasetError;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gl_seq_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::vector<rec::LabelledSequence> smallSet() {
  std::vector<rec::LabelledSequence> items;
  for (int t = 0; t < 3; ++t) {
    items.push_back({"hit_" + std::to_string(t), "hit", t < 2 ? "train" : "test",
                     rec::syntheticGesture("hit", 20 + 3 * t, 0.03, 10 + t)});
    items.push_back({"hug_" + std::to_string(t), "hug", t < 2 ? "train" : "test",
                     rec::syntheticGesture("hug", 22 + 2 * t, 0.03, 20 + t)});
  }
  return items;
}

}  // namespace

TEST(SequenceEncoding, OneFixedWidthRowPerFrame) {
  const auto seq = rec::syntheticGesture("hit", 12);
  const cv::Mat m = rec::encodeSequence(seq);
  ASSERT_EQ(m.rows, 12);
  ASSERT_EQ(m.cols, rec::kSequenceColumns);
  ASSERT_EQ(static_cast<int>(rec::sequenceColumns().size()), rec::kSequenceColumns);
  EXPECT_EQ(rec::sequenceColumns()[0], "head_present");
  EXPECT_EQ(rec::sequenceColumns()[3 * 7 + 1], "right_hand_x");
  const int rh = seq[5].find(gesture_learning::common::VertexKind::RightHand);
  EXPECT_FLOAT_EQ(m.at<float>(5, 3 * 7 + 1), seq[5].vertices[rh].x);
  EXPECT_FLOAT_EQ(m.at<float>(5, 24), 2.f);  // left-hand details
  EXPECT_NEAR(m.at<float>(5, 25), 0.0, 1e-6);  // mean dx of (+0.1, -0.1)
  auto bad = seq;
  bad[3].vertices[0].y = std::numeric_limits<float>::infinity();
  EXPECT_THROW(rec::encodeSequence(bad), rec::InputError);
}

TEST_F(TempDir, DatasetIsWrittenByteIdenticallyAndReadBack) {
  const auto items = smallSet();
  rec::writeAffinityDataset((dir_ / "a").string(), items, rec::AffinityParams{});
  rec::writeAffinityDataset((dir_ / "b").string(), smallSet(), rec::AffinityParams{});
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "a")) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path rel = fs::relative(e.path(), dir_ / "a");
    EXPECT_EQ(slurp(e.path()), slurp(dir_ / "b" / rel)) << rel;
  }
  EXPECT_EQ(files, 6 + 6 + 2);  // matrices, sequences, labels.csv, affinity.yaml

  const auto ds = gesture_learning::common::readDataset((dir_ / "a").string());
  ASSERT_EQ(ds.entries.size(), 6u);
  EXPECT_EQ(ds.entries[0].file, "hit_0.yaml");
  EXPECT_EQ(ds.entries[4].split, "test");
  EXPECT_EQ(ds.matrices[0].rows, 20);  // raw N x N: resizing belongs to the model
  EXPECT_EQ(cv::norm(ds.matrices[0], rec::affinityMatrix(items[0].graphs, rec::AffinityParams{}), cv::NORM_INF), 0);

  const rec::SequenceSet set = rec::readSequenceSet((dir_ / "a").string());
  ASSERT_EQ(set.sequences.size(), 6u);
  EXPECT_EQ(set.labels[1], "hug");
  EXPECT_EQ(cv::norm(set.sequences[2], rec::encodeSequence(items[2].graphs), cv::NORM_INF), 0);
  std::string label;
  rec::readSequenceFile((dir_ / "a" / "sequences" / "hug_1.yaml").string(), &label);
  EXPECT_EQ(label, "hug");
}

TEST_F(TempDir, BadDatasetInputIsRefusedWithTheStem) {
  auto items = smallSet();
  items[3].graphs.clear();
  try {
    rec::writeAffinityDataset((dir_ / "x").string(), items, rec::AffinityParams{});
    FAIL() << "empty sequence accepted";
  } catch (const rec::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'hug_1'"), std::string::npos) << e.what();
  }
  items = smallSet();
  items[1].stem = items[0].stem;
  EXPECT_THROW(rec::writeAffinityDataset((dir_ / "x").string(), items, rec::AffinityParams{}), rec::InputError);
  items = smallSet();
  items[0].graphs[2].vertices[1].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(rec::writeAffinityDataset((dir_ / "x").string(), items, rec::AffinityParams{}), rec::InputError);
  std::ofstream(dir_ / "broken.yaml") << "%YAML:1.0\n---\nformat: \"something/else\"\n";
  EXPECT_THROW(rec::readSequenceFile((dir_ / "broken.yaml").string()), DatasetError);
  EXPECT_THROW(rec::readSequenceFile((dir_ / "missing.yaml").string()), DatasetError);
}

TEST(Dtw, MatchesHandComputedExample) {
  // a = 0, 1, 2 and b = 0, 2 (one column). Cost |a_i - b_j|; the best path (0,0) (1,0)|(1,1) (2,1) costs
  // 0 + 1 + 0 = 1; normalised by n + m = 5.
  const cv::Mat a = (cv::Mat_<float>(3, 1) << 0.f, 1.f, 2.f);
  const cv::Mat b = (cv::Mat_<float>(2, 1) << 0.f, 2.f);
  EXPECT_DOUBLE_EQ(rec::dtwDistance(a, b, 1.0), 0.2);
  EXPECT_DOUBLE_EQ(rec::dtwDistance(b, a, 1.0), 0.2);
  EXPECT_DOUBLE_EQ(rec::dtwDistance(a, a, 0.2), 0.0);
  // Two columns: Euclidean per frame. A time-stretched copy is at distance 0, a shifted one is not.
  const cv::Mat c = (cv::Mat_<float>(3, 2) << 0, 0, 3, 4, 3, 4);
  const cv::Mat d = (cv::Mat_<float>(2, 2) << 0, 0, 3, 4);
  EXPECT_DOUBLE_EQ(rec::dtwDistance(c, d, 1.0), 0.0);
  const cv::Mat e = (cv::Mat_<float>(2, 2) << 0, 0, 0, 4);
  EXPECT_DOUBLE_EQ(rec::dtwDistance(d, e, 1.0), 3.0 / 4.0);
  // A narrow band forbids the warping that would make a far-off alignment cheap.
  const cv::Mat f = (cv::Mat_<float>(8, 1) << 9, 0, 0, 0, 0, 0, 0, 0);
  const cv::Mat g = (cv::Mat_<float>(8, 1) << 9, 9, 9, 9, 9, 0, 0, 0);
  EXPECT_DOUBLE_EQ(rec::dtwDistance(f, g, 1.0), 0.0);  // f's first frame absorbs g's five 9s
  EXPECT_DOUBLE_EQ(rec::dtwDistance(f, g, 0.1), 27.0 / 16.0);  // band 1: three 9s must meet zeros
  EXPECT_THROW(rec::dtwDistance(a, c, 1.0), rec::InputError);
  EXPECT_THROW(rec::dtwDistance(cv::Mat(), a, 1.0), rec::InputError);
}

TEST(Dtw, OneNearestNeighbourSeparatesSyntheticGestures) {
  std::vector<cv::Mat> train, test;
  std::vector<std::string> labels, truth;
  const char* gestures[] = {"hit", "hug", "wave"};
  for (int t = 0; t < 4; ++t)
    for (const char* g : gestures) {
      const cv::Mat m = rec::encodeSequence(rec::syntheticGesture(g, 25 + 2 * t, 0.05, 100 + t));
      if (t < 2) train.push_back(m), labels.push_back(g);
      else test.push_back(m), truth.push_back(g);
    }
  EXPECT_EQ(rec::dtw1nnPredict(train, labels, test, 0.2), truth);
  EXPECT_THROW(rec::dtw1nnPredict({}, {}, test, 0.2), rec::InputError);
}

TEST(SegmentBuffer, CutsTheSameFramesLiveAndOffline) {
  const auto stream = rec::syntheticGesture("wave", 90, 0.0, 1, 10.0);  // 3 s at 30 Hz from t = 10 s
  rec::SegmentBuffer live(1.0);
  EXPECT_FALSE(live.covers(10.5));
  for (const auto& g : stream) live.add(g);
  EXPECT_LE(live.newest() - 1.0, stream[60].stamp);  // older than 1 s dropped
  EXPECT_EQ(live.size(), 31u);
  EXPECT_TRUE(live.covers(stream.back().stamp));
  EXPECT_FALSE(live.covers(stream.back().stamp + 0.001));
  const double start = stream[70].stamp, end = stream[80].stamp;
  const auto a = live.take(start, end);
  const auto b = rec::selectSegment(stream, start, end);
  ASSERT_EQ(a.size(), 11u);  // both ends included
  ASSERT_EQ(b.size(), 11u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].stamp, b[i].stamp);
  EXPECT_TRUE(live.take(stream[10].stamp, stream[20].stamp).empty());  // dropped from the live buffer
  // A stream going back in time (bag loop) resets the buffer.
  EXPECT_FALSE(live.add(stream[0]));
  EXPECT_EQ(live.size(), 1u);

  const auto cut = rec::cutSegments(stream, {{stream[0].stamp, stream[29].stamp, "wave_000", "wave", ""},
                                             {stream[30].stamp, stream[89].stamp, "wave_001", "wave", "test"}});
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_EQ(cut[0].graphs.size(), 30u);
  EXPECT_EQ(cut[1].graphs.size(), 60u);
  EXPECT_EQ(cut[1].split, "test");
  try {
    rec::cutSegments(stream, {{100.0, 101.0, "late", "wave", ""}});
    FAIL() << "empty segment accepted";
  } catch (const rec::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'late'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(rec::cutSegments(stream, {{12.0, 11.0, "reversed", "wave", ""}}), rec::InputError);
}

TEST(SegmentBuffer, TheSameInstantsCutTheSameFramesFromABagAndAVideo) {
  // One recording at 30 Hz reaches the cut twice: from its bag (ros::Time: whole seconds + whole nanoseconds) and
  // from a video of it (frame number / fps), with boundaries read from a CSV printed with 10 significant digits. Compared as
  // raw doubles, boundary frames fell on different sides (17 of 40 segments one frame apart); in nanoseconds not.
  common::FeatureGraphSequence bag, video;
  for (int k = 0; k < 600; ++k) {
    common::FeatureGraph g;
    const double t = k / 30.0;
    const std::int64_t ns = std::llround(t * 1e9);
    g.stamp = static_cast<double>(ns / 1000000000) + static_cast<double>(ns % 1000000000) * 1e-9;  // toSec()
    bag.push_back(g);
    g.stamp = t;
    video.push_back(g);
  }
  int differing_raw = 0;
  for (int s = 1; s + 40 < 600; s += 7) {
    char text[64];
    std::snprintf(text, sizeof text, "%.10g,%.10g", bag[s].stamp, bag[s + 40].stamp);
    double start = 0, end = 0;
    ASSERT_EQ(std::sscanf(text, "%lf,%lf", &start, &end), 2);
    const auto a = rec::selectSegment(bag, start, end), b = rec::selectSegment(video, start, end);
    EXPECT_EQ(a.size(), 41u) << text;
    EXPECT_EQ(b.size(), 41u) << text;
    int raw_a = 0, raw_b = 0;  // what the raw comparison kept
    for (const auto& g : bag) raw_a += g.stamp >= start && g.stamp <= end;
    for (const auto& g : video) raw_b += g.stamp >= start && g.stamp <= end;
    differing_raw += raw_a != raw_b;
  }
  EXPECT_GT(differing_raw, 0) << "the fixture no longer shows the floating-point disagreement it guards against";
}
