// kind dtw_kernel (classifier.h): its reader (classifier.yaml + the prototypes file beside it) and its inference,
// the same computation as gesture_learning.classifier.DtwKernel (docs/MODEL_FORMATS.md).
#include "gesture_learning/recognition/classifier.h"

#include "gesture_learning/recognition/sequences.h"
#include "model_reader.h"

#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <sstream>

namespace gesture_learning::recognition {
namespace detail {
namespace {

// prototypes.yaml: P sequences of frames x kSequenceColumns values (row-major), one class name each.
void readPrototypes(const std::string& path, DtwKernelClassifier& c, long count) {
  const Reader r{path};
  if (!std::filesystem::is_regular_file(path)) throw ModelError(path + ": missing (the classifier's prototypes_file)");
  const YAML::Node root = loadYaml(path);
  r.header(root, "gesture_learning/prototypes");
  const long frames = r.integer(r.require(root, "frames", "frames"), "frames");
  if (frames != c.frames)
    r.fail("frames", "is " + std::to_string(frames) + ", but " + c.source + " needs " + std::to_string(c.frames));
  const long columns = r.integer(r.require(root, "columns", "columns"), "columns");
  if (columns != kSequenceColumns)
    r.fail("columns", "is " + std::to_string(columns) + ", encoded sequences have " + std::to_string(kSequenceColumns));
  const YAML::Node seqs = r.require(root, "sequences", "sequences");
  if (!seqs.IsSequence() || static_cast<long>(seqs.size()) != count) {
    std::ostringstream m;
    m << "expected " << count << " prototypes (field 'prototypes' of " << c.source << "), got "
      << (seqs.IsSequence() ? std::to_string(seqs.size()) : std::string("no list"));
    r.fail("sequences", m.str());
  }
  const YAML::Node labels = r.require(root, "labels", "labels");
  if (!labels.IsSequence() || labels.size() != seqs.size())
    r.fail("labels", "expected one class name per prototype");
  const std::set<std::string> names(c.class_names.begin(), c.class_names.end());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::string field = "labels[" + std::to_string(i) + "]";
    const std::string label = r.text(labels[i], field);
    if (!names.count(label)) r.fail(field, "'" + label + "' is not one of the class_names of " + c.source);
    c.prototype_labels.push_back(label);
  }
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    const Eigen::VectorXd v = r.vector(seqs[i], "sequences[" + std::to_string(i) + "]", frames * kSequenceColumns);
    cv::Mat m(static_cast<int>(frames), kSequenceColumns, CV_32F);
    for (long k = 0; k < v.size(); ++k) m.at<float>(static_cast<int>(k / kSequenceColumns),
                                                  static_cast<int>(k % kSequenceColumns)) = static_cast<float>(v[k]);
    c.prototypes.push_back(m);
    c.prototypes_double.push_back(toSequenceMatrix(m));
  }
}

}  // namespace

std::unique_ptr<ClassifierKind> readDtwKernel(const Reader& r, const YAML::Node& root) {
  auto c = std::make_unique<DtwKernelClassifier>();
  readClassifierCommon(r, root, *c);
  const long extra = c->pose_summary.size();  // optional: the scaled pose summary follows the similarities
  if (extra) r.pairs(r.require(root, "pose_scale", "pose_scale"), "pose_scale", extra, c->pose_a, c->pose_b);
  if (c->inputs != kSequenceColumns)
    r.fail("inputs", "dtw_kernel reads the " + std::to_string(kSequenceColumns) + " columns of an encoded sequence, "
                     "got " + std::to_string(c->inputs));
  const long k = static_cast<long>(c->class_names.size());
  const long frames = r.integer(r.require(root, "frames", "frames"), "frames");
  if (frames < 2 || frames > 10000) r.fail("frames", "expected an integer in 2..10000, got " + std::to_string(frames));
  c->frames = static_cast<int>(frames);
  c->band_fraction = r.real(r.require(root, "band_fraction", "band_fraction"), "band_fraction");
  if (c->band_fraction <= 0) r.fail("band_fraction", "must be positive");
  c->sigma = r.real(r.require(root, "sigma", "sigma"), "sigma");
  if (c->sigma <= 0) r.fail("sigma", "must be positive");
  r.pairs(r.require(root, "column_scale", "column_scale"), "column_scale", kSequenceColumns, c->column_a,
          c->column_b);
  const long count = r.integer(r.require(root, "prototypes", "prototypes"), "prototypes");
  if (count < 1 || count > 1000000) r.fail("prototypes", "expected an integer in 1..1000000");
  const YAML::Node coef = r.require(root, "coef", "coef");
  if (!coef.IsSequence() || static_cast<long>(coef.size()) != k)
    r.fail("coef", "expected " + std::to_string(k) + " rows (one per class, prototypes (+ pose summary) numbers "
                   "each)");
  c->coef.resize(k, count + extra);
  for (long j = 0; j < k; ++j)
    c->coef.row(j) = r.vector(coef[j], "coef[" + std::to_string(j) + "]", count + extra).transpose();
  c->intercept = r.vector(r.require(root, "intercept", "intercept"), "intercept", k);
  const std::string file = r.text(r.require(root, "prototypes_file", "prototypes_file"), "prototypes_file");
  if (file.empty() || file.find('/') != std::string::npos || file == "." || file == "..")
    r.fail("prototypes_file", "expected a file name next to the classifier, got '" + file + "'");
  c->prototypes_source = (std::filesystem::path(r.file).parent_path() / file).string();
  readPrototypes(c->prototypes_source, *c, count);
  return c;
}

}  // namespace detail

cv::Mat DtwKernelClassifier::prepare(const cv::Mat& encoded) const {
  if (encoded.empty() || encoded.cols != kSequenceColumns || encoded.type() != CV_32F) {
    std::ostringstream s;
    s << source << ": dtw_kernel takes an encoded sequence (N x " << kSequenceColumns << " float), got "
      << encoded.rows << " x " << encoded.cols << " (type " << encoded.type() << ")";
    throw InputError(s.str());
  }
  if (!cv::checkRange(encoded)) throw InputError(source + ": the sequence holds NaN or infinite values");
  cv::Mat r;
  // INTER_AREA: frame averaging when shortened; the same OpenCV code as cv2.resize on the Python side
  if (encoded.rows == frames) r = encoded.clone();
  else cv::resize(encoded, r, cv::Size(encoded.cols, frames), 0, 0, cv::INTER_AREA);
  for (int i = 0; i < r.rows; ++i) {
    float* row = r.ptr<float>(i);
    for (int j = 0; j < r.cols; ++j)
      row[j] = static_cast<float>(column_a[j] * static_cast<double>(row[j]) + column_b[j]);
  }
  return r;
}

Eigen::VectorXd DtwKernelClassifier::similarities(const cv::Mat& encoded) const {
  const SequenceMatrix x = toSequenceMatrix(prepare(encoded));
  if (prototypes_double.size() != prototypes.size())
    throw InputError(source + ": the prototypes were not converted (set them through the reader)");
  Eigen::VectorXd k(static_cast<Eigen::Index>(prototypes.size()));
  for (std::size_t p = 0; p < prototypes.size(); ++p)
    k[static_cast<Eigen::Index>(p)] = std::exp(-dtwDistance(x, prototypes_double[p], band_fraction) / sigma);
  return k;
}

Eigen::VectorXd DtwKernelClassifier::probabilities(const Eigen::VectorXd&) const {
  throw InputError(source + ": classifier kind dtw_kernel classifies the segment's sequence, not detector outputs");
}

Eigen::VectorXd DtwKernelClassifier::sequenceProbabilities(const cv::Mat& encoded) const {
  Eigen::VectorXd f = similarities(encoded);
  if (const int extra = pose_summary.size()) {
    f.conservativeResize(f.size() + extra);
    f.tail(extra) = pose_a.cwiseProduct(poseSummary(encoded, pose_summary)) + pose_b;
  }
  if (f.size() != coef.cols())
    throw InputError(source + ": " + std::to_string(f.size()) + " features for a coef of " +
                     std::to_string(coef.cols()) + " columns");
  const Eigen::VectorXd d = coef * f + intercept;
  detail::requireFinite(d, source + ": decision values (coef or intercept too large)");
  const Eigen::VectorXd e = (d.array() - d.maxCoeff()).exp();
  return e / e.sum();
}

}  // namespace gesture_learning::recognition
