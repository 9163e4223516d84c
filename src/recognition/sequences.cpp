#include "gesture_learning/recognition/sequences.h"

#include "gesture_learning/common/text_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

namespace gesture_learning::recognition {
namespace {

namespace fs = std::filesystem;
using common::DatasetError;
using common::VertexKind;

constexpr int kBodyKinds = 8;

}  // namespace

const std::vector<std::string>& sequenceColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (int k = 0; k < kBodyKinds; ++k) {
      const std::string n = common::vertexKindName(static_cast<VertexKind>(k));
      c.push_back(n + "_present");
      c.push_back(n + "_x");
      c.push_back(n + "_y");
    }
    for (const char* hand : {"left_hand", "right_hand"}) {
      c.push_back(std::string(hand) + "_details");
      c.push_back(std::string(hand) + "_detail_dx");
      c.push_back(std::string(hand) + "_detail_dy");
    }
    for (const char* n : {"subject_found", "displacement_x", "displacement_y", "motion_energy"}) c.push_back(n);
    return c;
  }();
  return columns;
}

cv::Mat encodeSequence(const common::FeatureGraphSequence& sequence) {
  cv::Mat m = cv::Mat::zeros(static_cast<int>(sequence.size()), kSequenceColumns, CV_32F);
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    const auto& g = sequence[i];
    validateGraph(g, "frame " + std::to_string(i));
    float* row = m.ptr<float>(static_cast<int>(i));
    for (int k = 0; k < kBodyKinds; ++k) {
      const int v = g.find(static_cast<VertexKind>(k));
      if (v < 0) continue;
      row[3 * k] = 1.f;
      row[3 * k + 1] = g.vertices[v].x;
      row[3 * k + 2] = g.vertices[v].y;
    }
    // Details: count and mean offset from their hand, per hand (the fixed-width summary of a variable set).
    for (int h = 0; h < 2; ++h) {
      const VertexKind hand = h == 0 ? VertexKind::LeftHand : VertexKind::RightHand;
      int count = 0;
      double dx = 0, dy = 0;
      for (const auto& v : g.vertices) {
        if (v.kind != VertexKind::Detail || v.parent < 0 || v.parent >= static_cast<int>(g.vertices.size())) continue;
        const auto& p = g.vertices[v.parent];
        if (p.kind != hand) continue;
        ++count;
        dx += v.x - p.x;
        dy += v.y - p.y;
      }
      float* d = row + 3 * kBodyKinds + 3 * h;
      d[0] = static_cast<float>(count);
      d[1] = count ? static_cast<float>(dx / count) : 0.f;
      d[2] = count ? static_cast<float>(dy / count) : 0.f;
    }
    float* tail = row + 3 * kBodyKinds + 6;
    tail[0] = g.subject_found ? 1.f : 0.f;
    tail[1] = g.displacement_x;
    tail[2] = g.displacement_y;
    tail[3] = g.motion_energy;
  }
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      if (!std::isfinite(m.at<float>(r, c)))
        throw InputError("frame " + std::to_string(r) + ": " + sequenceColumns()[c] + " is not finite");
  return m;
}

void writeSequenceFile(const std::string& path, const cv::Mat& encoded, const std::string& label) {
  cv::FileStorage out(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!out.isOpened()) throw DatasetError(path + ": cannot open for writing");
  out << "format" << "gesture_learning/sequence";
  out << "version" << 1;
  out << "label" << label;
  out << "columns" << "[";
  for (const auto& c : sequenceColumns()) out << c;
  out << "]";
  out << "mat" << encoded;
  out.release();
}

namespace {
cv::Mat readSequenceNodes(const cv::FileStorage& in, const std::string& path, std::string* label);
}

cv::Mat readSequenceFile(const std::string& path, std::string* label) {
  std::string text;
  try {
    text = common::readTextFile(path);
  } catch (const common::TextFileError& e) {
    throw DatasetError(e.what());
  }
  // checked before FileStorage parses it by recursion (text_file.h)
  const std::string nesting = common::nestingProblem(text);
  if (!nesting.empty()) throw DatasetError(path + ": " + nesting);
  cv::FileStorage in;
  try {
    in.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const std::exception& e) {  // cv::Exception, and std::length_error for some malformed tags
    throw DatasetError(path + ": FileStorage could not parse it: " + e.what());
  }
  if (!in.isOpened()) throw DatasetError(path + ": not a FileStorage YAML file");
  try {  // FileStorage throws cv::Exception for a node of the wrong kind: named with the file
    return readSequenceNodes(in, path, label);
  } catch (const cv::Exception& e) {
    throw DatasetError(path + ": " + e.msg);
  }
}

namespace {
cv::Mat readSequenceNodes(const cv::FileStorage& in, const std::string& path, std::string* label) {
  const std::string format = in["format"].isString() ? in["format"].string() : "";
  if (format != "gesture_learning/sequence")
    throw DatasetError(path + ": field 'format': expected 'gesture_learning/sequence', got '" + format + "'");
  if (!in["version"].isInt() || static_cast<int>(in["version"]) != 1)
    throw DatasetError(path + ": field 'version': this reader knows version 1");
  if (label) *label = in["label"].isString() ? in["label"].string() : "";
  if (in["mat"].empty()) throw DatasetError(path + ": field 'mat': missing or empty");
  common::checkMatrixNode(in["mat"], path + ": field 'mat'");
  cv::Mat m;
  try {
    in["mat"] >> m;
  } catch (const cv::Exception& e) {
    throw DatasetError(path + ": field 'mat': " + e.msg);
  }
  if (m.empty()) throw DatasetError(path + ": field 'mat': missing or empty");
  if (m.cols != kSequenceColumns)
    throw DatasetError(path + ": field 'mat': " + std::to_string(m.cols) + " columns, expected " +
                       std::to_string(kSequenceColumns));
  m.convertTo(m, CV_32F);
  if (!cv::checkRange(m)) throw DatasetError(path + ": field 'mat': holds NaN or infinite values");
  return m;
}
}  // namespace

void writeAffinityDataset(const std::string& folder, const std::vector<LabelledSequence>& items,
                          const AffinityParams& params) {
  if (items.empty()) throw InputError(folder + ": no sequences to write");
  std::set<std::string> stems;
  std::vector<common::DatasetEntry> entries;
  std::vector<cv::Mat> matrices, encoded;
  for (const auto& it : items) {
    if (it.stem.empty() || it.stem.find('/') != std::string::npos || it.stem.find(',') != std::string::npos)
      throw InputError("dataset stem '" + it.stem + "': must be non-empty, without '/' or ','");
    if (!stems.insert(it.stem).second) throw InputError("dataset stem '" + it.stem + "' appears twice");
    if (it.label.empty()) throw InputError("sequence '" + it.stem + "': empty label");
    try {
      matrices.push_back(affinityMatrix(it.graphs, params));
      encoded.push_back(encodeSequence(it.graphs));
    } catch (const InputError& e) {
      throw InputError("sequence '" + it.stem + "': " + e.what());
    }
    entries.push_back({it.stem + ".yaml", it.label, it.split});
  }
  common::writeDataset(folder, entries, matrices);
  fs::create_directories(fs::path(folder) / "sequences");
  for (std::size_t i = 0; i < items.size(); ++i)
    writeSequenceFile((fs::path(folder) / "sequences" / (items[i].stem + ".yaml")).string(), encoded[i],
                      items[i].label);
  // The constants the matrices were computed with: a dataset says how it was made.
  const std::string p = (fs::path(folder) / "affinity.yaml").string();
  cv::FileStorage out(p, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!out.isOpened()) throw DatasetError(p + ": cannot open for writing");
  out << "format" << "gesture_learning/affinity_params" << "version" << 1;
  out << "position_weight" << params.position_weight << "length_weight" << params.length_weight;
  out << "angle_weight" << params.angle_weight << "missing_vertex_cost" << params.missing_vertex_cost;
  out << "missing_edge_cost" << params.missing_edge_cost << "detail_weight" << params.detail_weight;
  out << "max_details_per_hand" << params.max_details_per_hand << "sigma" << params.sigma;
  out << "threshold" << params.threshold;
  out.release();
}

SequenceSet readSequenceSet(const std::string& folder) {
  const common::Dataset ds = common::readDataset(folder);
  SequenceSet set;
  for (const auto& e : ds.entries) {
    const fs::path stem = fs::path(e.file).stem();
    set.files.push_back(e.file);
    set.labels.push_back(e.label);
    set.splits.push_back(e.split);
    set.sequences.push_back(readSequenceFile((fs::path(folder) / "sequences" / (stem.string() + ".yaml")).string()));
  }
  return set;
}

SequenceMatrix toSequenceMatrix(const cv::Mat& m) {
  if (m.empty() || m.type() != CV_32F || m.dims != 2)
    throw InputError("dtw: an empty sequence or one that is not a float matrix (type " + std::to_string(m.type()) +
                     ")");
  SequenceMatrix out(m.rows, m.cols);
  for (int i = 0; i < m.rows; ++i) {
    const float* r = m.ptr<float>(i);
    for (int c = 0; c < m.cols; ++c) out(i, c) = static_cast<double>(r[c]);
  }
  return out;
}

double dtwDistance(const cv::Mat& a, const cv::Mat& b, double band_fraction) {
  if (a.empty() || b.empty()) throw InputError("dtw: an empty sequence");
  if (a.cols != b.cols || a.type() != CV_32F || b.type() != CV_32F)
    throw InputError("dtw: sequences of different widths or types (" + std::to_string(a.cols) + " vs " +
                     std::to_string(b.cols) + " columns)");
  return dtwDistance(toSequenceMatrix(a), toSequenceMatrix(b), band_fraction);
}

double dtwDistance(const SequenceMatrix& a, const SequenceMatrix& b, double band_fraction) {
  if (a.rows() == 0 || b.rows() == 0) throw InputError("dtw: an empty sequence");
  if (a.cols() != b.cols())
    throw InputError("dtw: sequences of different widths (" + std::to_string(a.cols()) + " vs " +
                     std::to_string(b.cols()) + " columns)");
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(b.rows());
  const int band = std::max(static_cast<int>(std::ceil(band_fraction * std::max(n, m))), std::abs(n - m));
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> prev(m + 1, inf), cur(m + 1, inf);
  prev[0] = 0;  // D[-1][-1] = 0: the path starts at (0, 0)
  for (int i = 0; i < n; ++i) {
    std::fill(cur.begin(), cur.end(), inf);
    const int lo = std::max(0, i - band), hi = std::min(m - 1, i + band);
    for (int j = lo; j <= hi; ++j) {
      // cur[j + 1] = D[i][j]; prev[j] = D[i-1][j-1], prev[j+1] = D[i-1][j], cur[j] = D[i][j-1]
      cur[j + 1] = std::sqrt((a.row(i) - b.row(j)).squaredNorm()) + std::min({prev[j], prev[j + 1], cur[j]});
    }
    std::swap(prev, cur);
    prev[0] = inf;
  }
  return prev[m] / (n + m);
}

std::vector<std::string> dtw1nnPredict(const std::vector<cv::Mat>& train, const std::vector<std::string>& labels,
                                       const std::vector<cv::Mat>& test, double band_fraction) {
  if (train.empty() || train.size() != labels.size())
    throw InputError("dtw 1-NN: need as many training labels as training sequences, and at least one");
  std::vector<std::string> out;
  for (const auto& t : test) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t arg = 0;
    for (std::size_t k = 0; k < train.size(); ++k) {
      const double d = dtwDistance(t, train[k], band_fraction);
      if (d < best) best = d, arg = k;
    }
    out.push_back(labels[arg]);
  }
  return out;
}

}  // namespace gesture_learning::recognition
