// dataset_info DIR: reads a dataset folder (labels.csv + matrices) and prints what it holds.
// Exits 1 with the reader's message when anything in the folder is malformed.
#include "gesture_learning/common/dataset.h"

#include <iostream>
#include <map>
#include <string>

int main(int argc, char** argv) {
  const std::string usage = "usage: dataset_info DATASET_FOLDER\n"
                            "Reads labels.csv and every matrix it names; prints the counts per class and size.\n"
                            "Exits 1 naming the file and line when anything in the folder is malformed.\n";
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << usage;
    return 0;
  }
  if (argc != 2) {
    std::cerr << usage;
    return 2;
  }
  try {
    const auto ds = gesture_learning::common::readDataset(argv[1]);
    std::map<std::string, int> perClass;
    std::map<std::string, int> perSize;
    for (std::size_t i = 0; i < ds.entries.size(); ++i) {
      ++perClass[ds.entries[i].label];
      ++perSize[std::to_string(ds.matrices[i].rows) + "x" + std::to_string(ds.matrices[i].cols)];
    }
    std::cout << ds.folder << ": " << ds.entries.size() << " matrices, " << perClass.size() << " classes\n";
    for (const auto& [label, n] : perClass) std::cout << "  class " << label << ": " << n << "\n";
    for (const auto& [size, n] : perSize) std::cout << "  size " << size << ": " << n << "\n";
  } catch (const std::exception& e) {  // DatasetError names the file; anything else is still a clean exit
    std::cerr << "dataset_info: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
