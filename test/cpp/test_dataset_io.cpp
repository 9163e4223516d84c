// Dataset I/O: legacy OpenCV 2/3 files, round trips, and clear errors on broken files.
#include "gesture_learning/common/dataset.h"
#include "gesture_learning/common/legacy_yaml.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using gesture_learning::common::DatasetEntry;
using gesture_learning::common::DatasetError;
using gesture_learning::common::readDataset;
using gesture_learning::common::readMatrix;

namespace {

class DatasetIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gl_dataset_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const auto p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

  // The message of the DatasetError that reading `path` throws ("" if it does not throw).
  static std::string errorOf(const std::string& path) {
    try {
      readMatrix(path);
    } catch (const DatasetError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

// Written by hand the way OpenCV 2.4/3.x wrote the original project's affinity matrices: no `---` after the
// directive, keys in the order cols, data, dt, rows, and the data list wrapped over several lines.
const char* kLegacyFile =
    "%YAML:1.0\n"
    "mat: !!opencv-matrix\n"
    "   cols: 3\n"
    "   data: [ 1.00000000e+00, 2.5, -3.,\n"
    "       4., 5.25e-01, 6. ]\n"
    "   dt: f\n"
    "   rows: 2\n";

TEST_F(DatasetIo, ReadsLegacyOpenCv3FileWithKeysInAnyOrder) {
  const cv::Mat m = readMatrix(write("legacy.txt", kLegacyFile));
  ASSERT_EQ(m.rows, 2);
  ASSERT_EQ(m.cols, 3);
  EXPECT_EQ(m.type(), CV_32F);
  EXPECT_FLOAT_EQ(m.at<float>(0, 1), 2.5f);
  EXPECT_FLOAT_EQ(m.at<float>(1, 1), 0.525f);
  EXPECT_FLOAT_EQ(m.at<float>(1, 2), 6.0f);
}

TEST_F(DatasetIo, ReadsLegacyFileWithCanonicalKeyOrderButNoDocumentMarker) {
  const cv::Mat m = readMatrix(write("legacy2.yaml", "%YAML:1.0\nmat: !!opencv-matrix\n   rows: 1\n   cols: 2\n"
                                                     "   dt: d\n   data: [ 0.5, 0.25 ]\n"));
  ASSERT_EQ(m.cols, 2);
  EXPECT_DOUBLE_EQ(m.at<double>(0, 1), 0.25);
}

TEST_F(DatasetIo, NormalisationLeavesCanonicalTextAlone) {
  const std::string canonical = "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: f\n   data: [ 1. ]\n";
  EXPECT_EQ(gesture_learning::common::normaliseLegacyOpenCvYaml(canonical, "x"), canonical);
}

TEST_F(DatasetIo, RoundTripsADatasetWithSplits) {
  std::vector<DatasetEntry> entries;
  std::vector<cv::Mat> mats;
  cv::RNG rng(7);
  for (int i = 0; i < 6; ++i) {
    cv::Mat m(10, 10, CV_32F);
    rng.fill(m, cv::RNG::UNIFORM, 0.0, 1.0);
    mats.push_back(m);
    entries.push_back({"m" + std::to_string(i) + ".yaml", i % 2 ? "hug" : "hit", i < 4 ? "train" : "test"});
  }
  gesture_learning::common::writeDataset((dir_ / "ds").string(), entries, mats);
  const auto ds = readDataset((dir_ / "ds").string());
  ASSERT_EQ(ds.entries.size(), 6u);
  EXPECT_EQ(ds.classNames(), (std::vector<std::string>{"hit", "hug"}));
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(ds.entries[i].file, entries[i].file);
    EXPECT_EQ(ds.entries[i].label, entries[i].label);
    EXPECT_EQ(ds.entries[i].split, entries[i].split);
    EXPECT_EQ(cv::norm(ds.matrices[i], mats[i], cv::NORM_INF), 0.0);
  }
}

TEST_F(DatasetIo, RejectsBrokenMatrixFilesWithMessagesNamingFileAndProblem) {
  struct Case {
    const char* name;
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"empty.yaml", "", "empty"},
      {"not_yaml.yaml", "hello world\n", "no %YAML header"},
      {"no_mat.yaml", "%YAML:1.0\n---\nother: 3\n", "no 'mat' node"},
      {"count.yaml", "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 2\n   cols: 2\n   dt: f\n   data: [ 1., 2., 3. ]\n",
       "holds 3"},
      {"no_rows.yaml", "%YAML:1.0\nmat: !!opencv-matrix\n   cols: 2\n   dt: f\n   data: [ 1., 2. ]\n", "no 'rows'"},
      {"unclosed.yaml", "%YAML:1.0\nmat: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: f\n   data: [ 1., 2.\n",
       "not a closed"},
      {"nan.yaml", "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: f\n   data: [ 1., .Nan ]\n",
       "NaN"},
      {"garbage.yaml", "%YAML:1.0\n---\nmat: [ [ }\n", ""},
      {"zero_rows.yaml", "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 0\n   cols: 2\n   dt: f\n   data: [ ]\n",
       "must be positive"},
      {"negative_cols.yaml", "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: -2\n   dt: f\n   data: [ 1. ]\n",
       "must be positive"},
      {"data_scalar.yaml", "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: f\n   data: 1.\n",
       "'data' is not"},
      {"scalar_mat.yaml", "%YAML:1.0\n---\nmat: 3\n", "not an opencv-matrix"},
      // rows * cols is 2^32: as int it was 0, which an empty data list matched, and OpenCV asked for 16 GiB
      {"overflow.yaml", "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 65536\n   cols: 65536\n   dt: d\n   data: []\n",
       "= 4294967296 values"},
      // found by test_fuzz_readers: OpenCV's parser throws std::length_error (not cv::Exception) on this tag
      {"quote_in_tag.yaml", "%YAML:1.0\n---\nmat: !!opencv-\"atrix\n   rows: 10\n   : 10\n   ", "FileStorage"},
      {"overflow_odd.yaml", "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 65536\n   cols: 65537\n   dt: d\n   data: []\n",
       "= 4295032832 values"},
  };
  for (const auto& c : cases) {
    const std::string path = write(c.name, c.text);
    const std::string msg = errorOf(path);
    EXPECT_FALSE(msg.empty()) << c.name << " was accepted";
    EXPECT_NE(msg.find(c.name), std::string::npos) << "message does not name the file: " << msg;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.name << ": " << msg;
  }
  EXPECT_NE(errorOf((dir_ / "absent.yaml").string()).find("cannot open"), std::string::npos);
}

TEST_F(DatasetIo, DeeplyNestedFilesAreRefusedNotParsed) {
  // 40 000 nested lists overflowed FileStorage's recursive parser (SIGSEGV) in every reader
  const std::string path = write("deep.yaml", "%YAML:1.0\n---\nmat: " + std::string(40000, '[') +
                                                  std::string(40000, ']') + "\n");
  EXPECT_NE(errorOf(path).find("nested deeper than"), std::string::npos) << errorOf(path);
}

TEST_F(DatasetIo, SymlinkLoopsAndOverlongNamesInLabelsAreNamed) {
  fs::create_symlink(dir_ / "loop.yaml", dir_ / "loop.yaml");  // a link to itself: ELOOP, which aborted dataset_info
  const std::pair<std::string, const char*> cases[] = {
      {"file,label\nloop.yaml,1\n", "loop.yaml"},
      {"file,label\n" + std::string(5000, 'x') + ".yaml,1\n", "line 2"},
  };
  for (const auto& [csv, expected] : cases) {
    write("labels.csv", csv);
    try {
      readDataset(dir_.string());
      ADD_FAILURE() << "accepted";
    } catch (const DatasetError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST_F(DatasetIo, RejectsBrokenLabelFiles) {
  write("a.yaml", "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: f\n   data: [ 1. ]\n");
  const std::pair<const char*, const char*> cases[] = {
      {"name,class\na.yaml,1\n", "header must be"},
      {"file,label\nb.yaml,1\n", "missing file 'b.yaml'"},
      {"file,label\na.yaml\n", "expected 2 columns"},
      {"file,label,split\na.yaml,1,validation\n", "split must be"},
      {"file,label\na.yaml,1\na.yaml,2\n", "listed twice"},
      {"file,label\n", "lists no matrices"},
      {"file,label\na.yaml,\n", "empty label"},
  };
  for (const auto& [csv, expected] : cases) {
    write("labels.csv", csv);
    try {
      readDataset(dir_.string());
      ADD_FAILURE() << "accepted labels.csv:\n" << csv;
    } catch (const DatasetError& e) {
      EXPECT_NE(std::string(e.what()).find("labels.csv"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

}  // namespace
