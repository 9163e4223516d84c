// check_files KIND FILE...: reads each file with the package's C++ reader of that kind and prints one line per
// file, "OK <file>" or "ERROR <file>: <the reader's message>". Exits 0 when every file was read, 1 otherwise.
// For a researcher, a check of a file before a nodelet loads it; for the tests, the C++ side of the check that
// the C++ and Python readers accept and refuse the same files (test/python/test_cross_language_readers.py).
// KIND: matrix, sequence, detectors, classifier, dataset (a folder with labels.csv).
#include "gesture_learning/common/dataset.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/sequences.h"

#include <cstdio>
#include <exception>
#include <functional>
#include <map>
#include <string>

namespace rec = gesture_learning::recognition;
namespace common = gesture_learning::common;

int main(int argc, char** argv) {
  const std::map<std::string, std::function<void(const std::string&)>> readers = {
      {"matrix", [](const std::string& p) { common::readMatrix(p); }},
      {"sequence", [](const std::string& p) { rec::readSequenceFile(p); }},
      {"detectors", [](const std::string& p) { rec::loadDetectorBank(p); }},
      {"classifier", [](const std::string& p) { rec::makeClassifier(p); }},
      {"dataset", [](const std::string& p) { common::readDataset(p); }},
  };
  const std::string usage =
      "usage: check_files KIND FILE...\n"
      "Reads each FILE with the C++ reader of KIND (matrix, sequence, detectors, classifier, dataset) and prints\n"
      "'OK FILE' or 'ERROR FILE: message' per file. Exits 0 when all were read, 1 when any was refused.\n";
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::printf("%s", usage.c_str());
    return 0;
  }
  if (argc < 3 || !readers.count(argv[1])) {
    std::fprintf(stderr, "%s", usage.c_str());
    return 2;
  }
  const auto& read = readers.at(argv[1]);
  int refused = 0;
  for (int i = 2; i < argc; ++i) {
    try {
      read(argv[i]);
      std::printf("OK %s\n", argv[i]);
    } catch (const std::exception& e) {
      ++refused;
      std::string msg = e.what();
      for (char& c : msg)
        if (c == '\n') c = ' ';  // one line per file
      std::printf("ERROR %s: %s\n", argv[i], msg.c_str());
    }
  }
  return refused ? 1 : 0;
}
