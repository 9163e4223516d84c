// Dataset I/O shared by the C++ tools and (in Python) gesture_learning.datasets.
//
// A dataset is a folder of matrices, one OpenCV FileStorage YAML file each (node `mat`), plus `labels.csv`
// with a header and columns `file,label[,split]` (label an integer or a name, split `train` or `test`).
// Files written by OpenCV 2.x/3.x (no `---` after `%YAML:1.0`, matrix keys in any order) are read too.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace gesture_learning::common {

// Every I/O problem of a dataset: the message names the file (and line or field) and what is wrong.
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads node `mat` of one matrix file. Throws DatasetError when the file is missing, empty, not a FileStorage
// YAML file, has no `mat` matrix, has data that do not match rows x cols, or holds non-finite values.
cv::Mat readMatrix(const std::string& path);

// Throws DatasetError (message starting with `where`) unless `node` is an opencv-matrix whose positive integer
// rows and cols match the length of its data list: checked before OpenCV allocates rows x cols.
void checkMatrixNode(const cv::FileNode& node, const std::string& where);

// Writes `mat` (single channel) as node `mat`, in the format OpenCV 4 reads and writes.
void writeMatrix(const std::string& path, const cv::Mat& mat);

struct DatasetEntry {
  std::string file;   // path relative to the dataset folder
  std::string label;  // class label as written in labels.csv (integer or name)
  std::string split;  // "train", "test" or "" when labels.csv has no split column
};

struct Dataset {
  std::string folder;
  std::vector<DatasetEntry> entries;
  std::vector<cv::Mat> matrices;  // one per entry, same order

  // Distinct labels in order of first appearance.
  std::vector<std::string> classNames() const;
};

// Reads labels.csv and every matrix it names. Throws DatasetError naming the file and line on a problem.
Dataset readDataset(const std::string& folder);

// Writes every matrix and labels.csv (with a split column when any entry has a split). Creates the folder.
void writeDataset(const std::string& folder, const std::vector<DatasetEntry>& entries,
                  const std::vector<cv::Mat>& matrices);

}  // namespace gesture_learning::common
