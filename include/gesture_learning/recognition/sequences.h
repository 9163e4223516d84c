// Feature-graph sequences as fixed-width matrices (one row per frame), their files, and the dataset-writing half
// of the extraction tool. The format is documented in docs/RECOGNITION.md ("Sequence files").
#pragma once

#include "gesture_learning/common/dataset.h"
#include "gesture_learning/common/feature_graph.h"
#include "gesture_learning/recognition/affinity.h"

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace gesture_learning::recognition {

// Column names of the encoding, in order (kSequenceColumns of them).
const std::vector<std::string>& sequenceColumns();
constexpr int kSequenceColumns = 34;

// One row per frame (CV_32F, N x kSequenceColumns). Validates every frame (InputError on NaN etc.).
cv::Mat encodeSequence(const common::FeatureGraphSequence& sequence);

// sequences/<stem>.yaml: FileStorage YAML with format, version, label, columns and node `mat`.
void writeSequenceFile(const std::string& path, const cv::Mat& encoded, const std::string& label);
// Reads one; throws common::DatasetError naming the file and field.
cv::Mat readSequenceFile(const std::string& path, std::string* label = nullptr);

struct LabelledSequence {
  std::string stem;   // file name without extension: <stem>.yaml and sequences/<stem>.yaml
  std::string label;  // class name
  std::string split;  // "train", "test" or "" (then labels.csv has no split column)
  common::FeatureGraphSequence graphs;
};

// Writes a dataset folder: one N x N affinity matrix per sequence (<stem>.yaml, raw: resizing and normalisation
// belong to the model, docs/MODEL_FORMATS.md), labels.csv, sequences/<stem>.yaml and affinity.yaml (the constants
// used). Deterministic: the same input gives byte-identical files. Throws InputError naming the stem on bad input
// (empty or duplicate stem, empty sequence, NaN), common::DatasetError on I/O problems.
void writeAffinityDataset(const std::string& folder, const std::vector<LabelledSequence>& items,
                          const AffinityParams& params);

struct SequenceSet {
  std::vector<std::string> files;  // as in labels.csv (<stem>.yaml)
  std::vector<std::string> labels;
  std::vector<std::string> splits;
  std::vector<cv::Mat> sequences;  // encoded, one per file
};
// Reads labels.csv of a dataset folder and sequences/<stem>.yaml for each entry.
SequenceSet readSequenceSet(const std::string& folder);

// Dynamic time warping (GRT's DTW classifier, the standard method): per-frame cost = Euclidean distance between
// rows; Sakoe-Chiba band |i - j| <= max(ceil(band_fraction * max(n, m)), |n - m|) (band_fraction >= 1: no band);
// result = accumulated cost / (n + m). Throws InputError on empty or mismatched-width sequences.
double dtwDistance(const cv::Mat& a, const cv::Mat& b, double band_fraction);

// A sequence in double, one row per frame (contiguous rows: the per-frame cost is one vectorised difference).
using SequenceMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// An encoded (CV_32F) sequence as a SequenceMatrix; InputError when it is empty or not CV_32F.
SequenceMatrix toSequenceMatrix(const cv::Mat& m);
// The same distance on sequences already in double: what dtw_kernel computes against every prototype of a model
// per segment, without converting the prototypes each time. Throws InputError as the cv::Mat version.
double dtwDistance(const SequenceMatrix& a, const SequenceMatrix& b, double band_fraction);

// 1-nearest-neighbour under dtwDistance; ties go to the earlier training sequence.
std::vector<std::string> dtw1nnPredict(const std::vector<cv::Mat>& train, const std::vector<std::string>& labels,
                                       const std::vector<cv::Mat>& test, double band_fraction);

}  // namespace gesture_learning::recognition
