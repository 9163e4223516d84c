// A seeded mutation fuzzer for every C++ file reader: the shipped files and test fixtures, mutated (bytes
// changed, YAML tokens and extreme numbers inserted, spans deleted, duplicated or cut off), must each either load
// or be refused with the reader's own error (a std::runtime_error whose message names the file) — never a crash,
// a hang, an allocation the input sized, or another exception type (cv::Exception, YAML::Exception without the
// file, std::bad_alloc). libFuzzer would need clang, which this project does not otherwise install; a fixed seed
// and count keep the run the same on every machine and bound its time (GL_FUZZ_SCALE scales the counts).
#include "gesture_learning/common/dataset.h"
#include "gesture_learning/common/legacy_yaml.h"
#include "gesture_learning/common/text_file.h"
#include "gesture_learning/common/yaml_file.h"
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/sequences.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/primitives.h"
#include "gesture_learning/vision/options.h"
#include "gesture_learning/vision/subject_detector.h"

#include <gtest/gtest.h>
#include <yaml-cpp/exceptions.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include <sys/resource.h>

#ifndef GL_SOURCE_DIR
#error "GL_SOURCE_DIR must be the package's source folder"
#endif

namespace fs = std::filesystem;
using namespace gesture_learning;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// Tokens that reach the parsers' and readers' corner cases: structure, types, and numbers at every limit.
const std::vector<std::string> kTokens = {
    "[", "]", "{", "}", "- ", ": ", ",", "\n", "\n  ", "#", "'", "\"", "&a ", "*a", "!!opencv-matrix", "~",
    "null", "[]", "{}", "-1", "0", "1", "2", "1e308", "-1e308", "nan", ".nan", ".inf", "-.inf", "65536",
    "2147483647", "-2147483648", "4294967297", "1e9", "0.5", "true", "abc", "\t", "%YAML:1.0\n", "---\n",
    std::string(200, '['), "\xff\xfe", std::string(1, '\0')};

// One to four seeded mutations of `text`.
std::string mutate(const std::string& text, std::mt19937& rng) {
  std::string s = text;
  auto pick = [&](std::size_t n) { return n == 0 ? std::size_t(0) : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const int count = 1 + static_cast<int>(pick(4));
  for (int k = 0; k < count; ++k) {
    const std::size_t at = pick(s.size() + 1);
    switch (pick(6)) {
      case 0:  // change one byte
        if (!s.empty()) s[std::min(at, s.size() - 1)] = "[]{}:,-#'\"!&*|>\n 0123456789.e"[pick(31)];
        break;
      case 1:  // insert a token
        s.insert(at, kTokens[pick(kTokens.size())]);
        break;
      case 2:  // delete a span
        s.erase(at, 1 + pick(16));
        break;
      case 3: {  // duplicate a span
        const std::size_t len = 1 + pick(64);
        s.insert(at, s.substr(at, len));
        break;
      }
      case 4:  // cut off
        s.resize(at);
        break;
      default: {  // replace the next number by an extreme one
        const std::size_t d = s.find_first_of("0123456789", at);
        if (d == std::string::npos) break;
        const std::size_t e = s.find_first_not_of("0123456789.e-", d);
        s.replace(d, (e == std::string::npos ? s.size() : e) - d, kTokens[18 + pick(15)]);
      }
    }
  }
  return s;
}

struct Outcome {
  int loaded = 0, refused = 0;
};

// Runs `read(path)` on `count` mutations of `seed_text` written to `path`; fails the test on anything but a load or
// a std::runtime_error naming `named` (the path, or for folder readers the folder).
Outcome fuzz(const std::string& what, const std::string& seed_text, const fs::path& path, int count,
             const std::function<void(const std::string&)>& read, const std::string& named = "") {
  const char* scale = std::getenv("GL_FUZZ_SCALE");
  if (scale && *scale) count = std::max(1, static_cast<int>(count * std::atof(scale)));
  std::mt19937 rng(std::hash<std::string>{}(what) & 0xffffffffu);  // a seed of its own per reader, fixed
  Outcome o;
  const std::string name = named.empty() ? path.string() : named;
  for (int i = 0; i < count; ++i) {
    const std::string input = mutate(seed_text, rng);
    spit(path, input);
    try {
      read(path.string());
      ++o.loaded;
    } catch (const YAML::Exception& e) {
      ADD_FAILURE() << what << " #" << i << ": yaml-cpp error escaped the reader: " << e.what();
    } catch (const std::runtime_error& e) {
      ++o.refused;
      if (std::string(e.what()).find(name) == std::string::npos)
        ADD_FAILURE() << what << " #" << i << ": the error does not name " << name << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << " #" << i << ": not the reader's error: " << e.what();
    }
    if (::testing::Test::HasFailure()) {
      spit(path.string() + ".failing", input);  // kept for a look
      break;
    }
  }
  std::cout << "[fuzz] " << what << ": " << count << " inputs, " << o.loaded << " loaded, " << o.refused
            << " refused\n";
  return o;
}

class FuzzReaders : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gl_fuzz_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
    else std::cout << "inputs kept in " << dir_ << "\n";
  }
  static fs::path source(const std::string& rel) { return fs::path(GL_SOURCE_DIR) / rel; }
  fs::path dir_;
};

const fs::path kTiny = "test/data/recognition/tiny_dataset";

// An allocation that a file's numbers sized (rows x cols, an image size) fails here as std::bad_alloc, which the
// fuzzer reports, instead of succeeding on a machine with memory to spare.
class AddressSpaceLimit : public ::testing::Environment {
  void SetUp() override {
    const rlimit limit{rlim_t(4) << 30, rlim_t(4) << 30};
    ASSERT_EQ(setrlimit(RLIMIT_AS, &limit), 0);
  }
};
const auto* const kLimit = ::testing::AddGlobalTestEnvironment(new AddressSpaceLimit);

}  // namespace

TEST_F(FuzzReaders, MatrixFiles) {
  const auto o = fuzz("matrix", slurp(source((kTiny / "hit_000.yaml").string())), dir_ / "m.yaml", 3000,
                      [](const std::string& p) { common::readMatrix(p); });
  EXPECT_GT(o.refused, 0);
}

TEST_F(FuzzReaders, LegacyOpenCvYaml) {
  // The normaliser alone, on a legacy (OpenCV 3) file: its text in, canonical text or DatasetError out.
  const std::string legacy =
      "%YAML:1.0\nmat: !!opencv-matrix\n   cols: 3\n   rows: 2\n   data: [ 1., 2., 3.,\n       4., 5., 6. ]\n   dt: d\n";
  fuzz("legacy yaml", legacy, dir_ / "legacy.yaml", 4000, [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    common::normaliseLegacyOpenCvYaml(ss.str(), p);
  });
}

TEST_F(FuzzReaders, LabelFilesOfADataset) {
  fs::copy(source(kTiny.string()), dir_ / "ds", fs::copy_options::recursive);
  // the folder reader, fed each mutation of labels.csv in turn: its errors name the folder or a file in it
  std::mt19937 rng(7);
  const std::string seed = slurp(source((kTiny / "labels.csv").string()));
  int refused = 0;
  for (int i = 0; i < 1500; ++i) {
    spit(dir_ / "ds" / "labels.csv", mutate(seed, rng));
    try {
      common::readDataset((dir_ / "ds").string());
    } catch (const common::DatasetError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find((dir_ / "ds").string()), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(refused, 0);
}

TEST_F(FuzzReaders, SequenceFiles) {
  const fs::path seq = source((kTiny / "sequences").string());
  const fs::path first = fs::directory_iterator(seq)->path();
  fuzz("sequence", slurp(first), dir_ / "s.yaml", 2000,
       [](const std::string& p) { recognition::readSequenceFile(p); });
}

TEST_F(FuzzReaders, DetectorBankAndClassifierFiles) {
  fuzz("detectors.yaml", slurp(source("test/data/recognition/detectors.yaml")), dir_ / "detectors.yaml", 2000,
       [](const std::string& p) { recognition::loadDetectorBank(p); });
  fuzz("classifier.yaml", slurp(source("test/data/recognition/classifier.yaml")), dir_ / "classifier.yaml", 2000,
       [](const std::string& p) { recognition::loadClassifier(p); });
  // Every kind through the factory (makeClassifier), the reader the nodelet and the tools use.
  for (const char* fixture : {"test/data/recognition/classifier.yaml", "test/data/recognition/classifier_lda.yaml"})
    fuzz(fixture, slurp(source(fixture)), dir_ / "classifier_kind.yaml", 2000,
         [](const std::string& p) { recognition::makeClassifier(p); });
}

TEST_F(FuzzReaders, RecognitionConfig) {
  fuzz("recognition.yaml", slurp(source("config/recognition.yaml")), dir_ / "recognition.yaml", 2000,
       [](const std::string& p) { recognition::loadRecognitionConfig(p); });
}

TEST_F(FuzzReaders, PrimitivesFiles) {
  fuzz("primitives.yaml", slurp(source("config/primitives.yaml")), dir_ / "primitives.yaml", 1500,
       [](const std::string& p) { sim::PrimitiveLibrary::fromFile(p); });
}

TEST_F(FuzzReaders, SimConfigFiles) {
  fuzz("sim.yaml", slurp(source("config/sim.yaml")), dir_ / "sim.yaml", 3000,
       [](const std::string& p) { sim::loadSimConfig(p); });
}

TEST_F(FuzzReaders, PerceptionOptionsFiles) {
  fuzz("perception.yaml", slurp(source("config/perception.yaml")), dir_ / "perception.yaml", 2000,
       [](const std::string& p) { vision::loadOptionsFile(p); });
}

TEST_F(FuzzReaders, SubjectDetectorFiles) {
  // The shipped detector is large (HOG weights), so fewer inputs: each parse takes milliseconds.
  fuzz("nao_detector.yaml", slurp(source("models/nao_detector.yaml")), dir_ / "detector.yaml", 300,
       [](const std::string& p) { vision::HogSvmDetectorFile::load(p); });
}

TEST(TextFile, DeepNestingIsRefusedBeforeAnyParserRecursesIntoIt) {
  EXPECT_EQ(common::nestingProblem("a: [1, [2, {b: 3}]]\n- - x\n"), "");
  EXPECT_NE(common::nestingProblem(std::string(65, '[') + std::string(65, ']')), "");
  EXPECT_EQ(common::nestingProblem(std::string(63, '[') + std::string(63, ']')), "");  // 63 + the top level
  EXPECT_NE(common::nestingProblem("x:\n" + std::string(40, ' ') + "- " + [] {
              std::string s;
              for (int i = 0; i < 70; ++i) s += "- ";
              return s;
            }() + "x\n"),
            "");
  // brackets inside quotes and comments are text, not collections
  EXPECT_EQ(common::nestingProblem("a: '" + std::string(100, '[') + "'\nb: \"" + std::string(100, '{') +
                                   "\"  # " + std::string(100, '[') + "\n"),
            "");
  const std::string deep = "%YAML:1.0\n---\nmat: " + std::string(40000, '[') + std::string(40000, ']') + "\n";
  const fs::path p = fs::temp_directory_path() / ("gl_deep_" + std::to_string(::getpid()) + ".yaml");
  spit(p, deep);
  try {
    common::readMatrix(p.string());
    ADD_FAILURE() << "a 40 000-deep file was read";
  } catch (const common::DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper than 64"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

TEST(TextFile, EveryShippedYamlFileIsWithinTheNestingLimit) {
  int checked = 0;
  for (const char* folder : {"config", "models", "test/data", "urdf"})
    for (const auto& e : fs::recursive_directory_iterator(fs::path(GL_SOURCE_DIR) / folder))
      if (e.is_regular_file() && e.path().extension() == ".yaml") {
        EXPECT_EQ(common::nestingProblem(slurp(e.path())), "") << e.path();
        ++checked;
      }
  EXPECT_GT(checked, 20);
}

TEST(TextFile, FoldersMissingFilesAndOversizedFilesAreNamed) {
  const fs::path d = fs::temp_directory_path() / ("gl_text_" + std::to_string(::getpid()));
  fs::create_directories(d);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const common::TextFileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { common::readTextFile(d.string()); }).find("is a folder"), std::string::npos);
  EXPECT_NE(message([&] { common::readTextFile((d / "nope").string()); }).find("missing"), std::string::npos);
  spit(d / "big", std::string(2000, 'x'));
  EXPECT_NE(message([&] { common::readTextFile((d / "big").string(), 1000); }).find("more than the 1000"),
            std::string::npos);
  fs::remove_all(d);
}

TEST(YamlFile, AliasesAreRefusedAndAByteOrderMarkIsNot) {
  // found by review: yaml-cpp shares aliased nodes, so a walk over "a: &a [1, *a]" recursed for ever (SIGSEGV)
  // and nine lines of ten aliases each expanded a billion times
  for (const std::string text : {"a: &a [1, *a]\n", "a: &a\n  b: *a\n", "x: &l0 [1]\ny: [*l0, *l0]\n"}) {
    try {
      common::parseYaml(text, "t.yaml");
      ADD_FAILURE() << "accepted " << text;
    } catch (const common::TextFileError& e) {
      EXPECT_NE(std::string(e.what()).find("not supported"), std::string::npos) << e.what();
    }
  }
  // '&' and '*' inside a value are text, and a UTF-8 byte-order mark is not a problem
  EXPECT_EQ(common::parseYaml("a: b & c\nd: 2 * 3\n", "t.yaml")["d"].as<std::string>(), "2 * 3");
  EXPECT_EQ(common::parseYaml("\xEF\xBB\xBF" "a: 1\nb: [x, y]\n", "t.yaml")["a"].as<int>(), 1);
}
