// The fixture of the model-file tests (test_recognition_model, test_classifier_kinds): a per-test folder to write
// model files into, a text editor to break them one field at a time, and the check that a reader refuses one with
// a ModelError naming what is wrong.
#pragma once

#include "gesture_learning/recognition/classifier.h"
#include "temp_dir_test.h"

#include <initializer_list>
#include <string>

namespace gesture_learning::test_util {

class ModelFileTest : public TempDirTest {
 protected:
  // The text with the first occurrence of `from` replaced by `to`.
  static std::string edit(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  }
  // Expects a ModelError whose message contains every one of `parts`.
  template <typename F>
  void expectModelError(F f, std::initializer_list<std::string> parts) {
    try {
      f();
      ADD_FAILURE() << "no ModelError";
    } catch (const recognition::ModelError& e) {
      for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
};

}  // namespace gesture_learning::test_util
