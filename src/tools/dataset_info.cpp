// dataset_info DIR: reads a dataset folder (labels.csv + matrices) and prints what it holds.
// Exits 1 with the reader's message when anything in the folder is malformed.
#include "gesture_learning/common/dataset.h"

#include <iostream>
#include <map>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: dataset_info DATASET_FOLDER\n";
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
  } catch (const gesture_learning::common::DatasetError& e) {
    std::cerr << "dataset_info: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
