#include "gesture_learning/recognition/classifier.h"

#include "gesture_learning/recognition/affinity.h"
#include "model_reader.h"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <sstream>
#include <utility>

namespace gesture_learning::recognition {
namespace detail {
namespace {

using KindReader = std::function<std::unique_ptr<ClassifierKind>(const Reader&, const YAML::Node&)>;

// The one table of kinds: a new kind is one entry here and its reader.
const std::vector<std::pair<std::string, KindReader>>& kindTable() {
  static const std::vector<std::pair<std::string, KindReader>> table = {
      {"rprop_mlp", readRpropMlp},
      {"lda", readLda},
      {"dtw_kernel", readDtwKernel},
  };
  return table;
}

}  // namespace

std::unique_ptr<ClassifierKind> readLda(const Reader& r, const YAML::Node& root) {
  auto c = std::make_unique<LdaClassifier>();
  if (const YAML::Node from = root["inputs_from"]) {
    const std::string v = r.text(from, "inputs_from");
    if (v == "pose_summary") c->uses_detectors = false;
    else if (v != "detectors_and_pose_summary")
      r.fail("inputs_from", "expected 'detectors_and_pose_summary' or 'pose_summary', got '" + v + "'");
  }
  readClassifierCommon(r, root, *c);
  const long k = static_cast<long>(c->class_names.size());
  r.pairs(r.require(root, "input_scale", "input_scale"), "input_scale", c->inputs, c->input_a, c->input_b);
  const YAML::Node coef = r.require(root, "coef", "coef");
  if (!coef.IsSequence()) r.fail("coef", "expected a list of K rows (one per class, inputs numbers each)");
  if (static_cast<long>(coef.size()) != k) {
    std::ostringstream m;
    m << "has " << coef.size() << " rows but class_names lists " << k << " classes";
    r.fail("coef", m.str());
  }
  c->coef.resize(k, c->inputs);
  for (long j = 0; j < k; ++j)
    c->coef.row(j) = r.vector(coef[j], "coef[" + std::to_string(j) + "]", c->inputs).transpose();
  c->intercept = r.vector(r.require(root, "intercept", "intercept"), "intercept", k);
  return c;
}

}  // namespace detail

Eigen::VectorXd ClassifierKind::ownInputs(const Eigen::VectorXd& x) const {
  if (uses_detectors ? x.size() != inputs : x.size() < inputs) {
    std::ostringstream s;
    s << source << ": the classifier takes " << inputs << " inputs ";
    if (uses_detectors)
      s << "(one per detector, then " << pose_summary.size() << " of the pose summary)";
    else
      s << "(the pose summary, after the detector outputs)";
    s << ", got " << x.size();
    throw InputError(s.str());
  }
  const Eigen::VectorXd own = x.tail(inputs);
  detail::requireFinite(own, "classifier input");
  return own;
}

Eigen::VectorXd ClassifierKind::sequenceProbabilities(const cv::Mat&) const {
  throw InputError(source + ": classifier kind " + kind() + " classifies detector outputs, not sequences");
}

Eigen::VectorXd LdaClassifier::decision(const Eigen::VectorXd& x) const {
  return coef * (input_a.cwiseProduct(ownInputs(x)) + input_b) + intercept;
}

Eigen::VectorXd LdaClassifier::probabilities(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd d = decision(x);
  detail::requireFinite(d, source + ": decision values (coef or input_scale too large)");
  const Eigen::VectorXd e = (d.array() - d.maxCoeff()).exp();
  return e / e.sum();
}

std::vector<std::string> classifierKinds() {
  std::vector<std::string> out;
  for (const auto& [name, reader] : detail::kindTable()) out.push_back(name);
  return out;
}

std::unique_ptr<ClassifierKind> makeClassifier(const std::string& path) {
  const detail::Reader r{path};
  const YAML::Node root = detail::loadYaml(path);
  r.header(root, "gesture_learning/classifier");
  std::string kind = "rprop_mlp";  // files written before the seam have no kind
  if (const YAML::Node k = root["kind"]) kind = r.text(k, "kind");
  for (const auto& [name, reader] : detail::kindTable())
    if (name == kind) return reader(r, root);
  std::string known;
  for (const auto& name : classifierKinds()) known += (known.empty() ? "" : ", ") + name;
  r.fail("kind", "unknown kind '" + kind + "'; known: " + known);
}

}  // namespace gesture_learning::recognition
