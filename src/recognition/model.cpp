#include "gesture_learning/recognition/model.h"

#include "gesture_learning/recognition/sequences.h"
#include "model_reader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

namespace gesture_learning::recognition {
using detail::loadYaml;
using detail::Reader;
using detail::requireFinite;

DetectorBank loadDetectorBank(const std::string& path) {
  const Reader r{path};
  const YAML::Node root = loadYaml(path);
  r.header(root, "gesture_learning/detectors");
  DetectorBank bank;
  bank.source = path;
  const long s = r.integer(r.require(root, "substrate_size", "substrate_size"), "substrate_size");
  if (s < 1 || s > 1024) r.fail("substrate_size", "must be in 1..1024, got " + std::to_string(s));
  bank.substrate_size = static_cast<int>(s);

  const YAML::Node pre = r.require(root, "preprocessing", "preprocessing");
  const std::string resize = r.text(r.require(pre, "resize", "preprocessing.resize"), "preprocessing.resize");
  if (resize != "inter_area") r.fail("preprocessing.resize", "only 'inter_area' is known, got '" + resize + "'");
  const std::string norm =
      r.text(r.require(pre, "normalisation", "preprocessing.normalisation"), "preprocessing.normalisation");
  if (norm == "minmax") bank.preprocessing.normalisation = Normalisation::MinMax;
  else if (norm == "none") bank.preprocessing.normalisation = Normalisation::None;
  else r.fail("preprocessing.normalisation", "expected 'minmax' or 'none', got '" + norm + "'");

  const std::string act = r.text(r.require(root, "activation", "activation"), "activation");
  if (act != "tanh") r.fail("activation", "only 'tanh' is known, got '" + act + "'");
  if (root["seed"]) bank.seed = static_cast<int>(r.integer(root["seed"], "seed"));

  const YAML::Node dets = r.require(root, "detectors", "detectors");
  if (!dets.IsSequence() || dets.size() == 0) r.fail("detectors", "expected a non-empty list of detectors");
  const long inputs = s * s;
  bank.weights.resize(static_cast<Eigen::Index>(dets.size()), inputs);
  bank.bias.resize(static_cast<Eigen::Index>(dets.size()));
  std::set<int> seen;
  for (std::size_t d = 0; d < dets.size(); ++d) {
    const std::string field = "detectors[" + std::to_string(d) + "]";
    const YAML::Node det = dets[d];
    const int id = static_cast<int>(r.integer(r.require(det, "id", field + ".id"), field + ".id"));
    if (!seen.insert(id).second) r.fail(field + ".id", "id " + std::to_string(id) + " appears twice");
    bank.ids.push_back(id);
    bank.bias[d] = r.real(r.require(det, "bias", field + ".bias"), field + ".bias");
    const YAML::Node w = r.require(det, "weights", field + ".weights");
    if (w.IsSequence() && static_cast<long>(w.size()) != inputs) {
      std::ostringstream m;
      m << "holds " << w.size() << " weights but substrate_size " << s << " needs " << inputs
        << " (S x S): the detector was evolved for another substrate size";
      r.fail(field + ".weights", m.str());
    }
    bank.weights.row(d) = r.vector(w, field + ".weights", inputs).transpose();
  }
  return bank;
}

namespace detail {

void readClassifierCommon(const Reader& r, const YAML::Node& root, ClassifierKind& c) {
  c.source = r.file;
  const YAML::Node names = r.require(root, "class_names", "class_names");
  if (!names.IsSequence() || names.size() == 0) r.fail("class_names", "expected a non-empty list of names");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string n = r.text(names[i], "class_names[" + std::to_string(i) + "]");
    if (n.empty()) r.fail("class_names[" + std::to_string(i) + "]", "empty name");
    if (!seen.insert(n).second) r.fail("class_names", "'" + n + "' appears twice");
    c.class_names.push_back(n);
  }
  const long inputs = r.integer(r.require(root, "inputs", "inputs"), "inputs");
  if (inputs < 1) r.fail("inputs", "must be positive");
  c.inputs = static_cast<int>(inputs);
  if (const YAML::Node ps = root["pose_summary"]) {
    const long bins = r.integer(r.require(ps, "time_bins", "pose_summary.time_bins"), "pose_summary.time_bins");
    if (bins < 0 || bins > kMaxTimeBins)
      r.fail("pose_summary.time_bins", "must be an integer >= 0 and <= " + std::to_string(kMaxTimeBins) + ", got " +
                                           std::to_string(bins));
    c.pose_summary.time_bins = static_cast<int>(bins);
    const YAML::Node vs = r.require(ps, "vertices", "pose_summary.vertices");
    if (!vs.IsSequence()) r.fail("pose_summary.vertices", "expected a list of vertex names");
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const std::string field = "pose_summary.vertices[" + std::to_string(i) + "]";
      common::VertexKind kind;
      if (!bodyVertexKind(r.text(vs[i], field), &kind))
        r.fail(field, "'" + vs[i].Scalar() + "' is not a body vertex (head .. right_hand)");
      for (common::VertexKind seen_kind : c.pose_summary.vertices)
        if (seen_kind == kind) r.fail(field, "'" + vs[i].Scalar() + "' is listed twice");
      c.pose_summary.vertices.push_back(kind);
    }
    if (bins > 0 && c.pose_summary.vertices.empty()) r.fail("pose_summary.vertices", "empty, but time_bins > 0");
    // Absent in models written before it existed: means only.
    if (const YAML::Node spread = ps["spread"]) c.pose_summary.spread = r.flag(spread, "pose_summary.spread");
  }
  if (c.uses_sequence) return;  // its inputs are the sequence's columns (its reader checks them)
  if (c.uses_detectors && c.pose_summary.size() >= inputs)
    r.fail("pose_summary", "its " + std::to_string(c.pose_summary.size()) +
                               " values leave no input for the detectors (inputs " + std::to_string(inputs) + ")");
  if (!c.uses_detectors && c.pose_summary.size() != inputs)
    r.fail("inputs", "the model reads the pose summary alone (inputs_from: pose_summary), whose " +
                         std::to_string(c.pose_summary.size()) + " values differ from inputs " +
                         std::to_string(inputs));
}

std::unique_ptr<ClassifierKind> readRpropMlp(const Reader& r, const YAML::Node& root) {
  auto out = std::make_unique<Classifier>();
  Classifier& c = *out;
  readClassifierCommon(r, root, c);
  const long k = static_cast<long>(c.class_names.size());
  const long inputs = c.inputs;
  r.pairs(r.require(root, "input_scale", "input_scale"), "input_scale", inputs, c.input_a, c.input_b);

  const YAML::Node layers = r.require(root, "layers", "layers");
  if (!layers.IsSequence() || layers.size() == 0) r.fail("layers", "expected a non-empty list of layers");
  long n_in = inputs;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string field = "layers[" + std::to_string(l) + "]";
    const YAML::Node ln = layers[l];
    Layer layer;
    const std::string act = r.text(r.require(ln, "activation", field + ".activation"), field + ".activation");
    if (act == "sigmoid_sym") layer.activation = Layer::Activation::SigmoidSym;
    else if (act == "identity") layer.activation = Layer::Activation::Identity;
    else r.fail(field + ".activation", "expected 'sigmoid_sym' or 'identity', got '" + act + "'");
    if (layer.activation == Layer::Activation::SigmoidSym) {
      layer.alpha = r.real(r.require(ln, "alpha", field + ".alpha"), field + ".alpha");
      layer.beta = r.real(r.require(ln, "beta", field + ".beta"), field + ".beta");
    }
    const YAML::Node w = r.require(ln, "weights", field + ".weights");
    if (!w.IsSequence() || w.size() == 0) r.fail(field + ".weights", "expected a list of rows (n_out x n_in)");
    const long n_out = static_cast<long>(w.size());
    layer.weights.resize(n_out, n_in);
    for (long j = 0; j < n_out; ++j) {
      const std::string rf = field + ".weights[" + std::to_string(j) + "]";
      if (w[j].IsSequence() && static_cast<long>(w[j].size()) != n_in) {
        std::ostringstream m;
        m << "has " << w[j].size() << " columns but the layer's input has " << n_in
          << (l == 0 ? " (= inputs)" : " (= outputs of the previous layer)");
        r.fail(rf, m.str());
      }
      layer.weights.row(j) = r.vector(w[j], rf, n_in).transpose();
    }
    layer.bias = r.vector(r.require(ln, "bias", field + ".bias"), field + ".bias", n_out);
    c.layers.push_back(std::move(layer));
    n_in = n_out;
  }
  if (n_in != k) {
    std::ostringstream m;
    m << "the last layer has " << n_in << " outputs but class_names lists " << k << " classes";
    r.fail("layers", m.str());
  }
  r.pairs(r.require(root, "output_scale", "output_scale"), "output_scale", k, c.output_a, c.output_b);
  const YAML::Node prob = r.require(root, "probabilities", "probabilities");
  const std::string method = r.text(r.require(prob, "method", "probabilities.method"), "probabilities.method");
  if (method != "softmax") r.fail("probabilities.method", "only 'softmax' is known, got '" + method + "'");
  c.temperature = r.real(r.require(prob, "temperature", "probabilities.temperature"), "probabilities.temperature");
  if (c.temperature <= 0) r.fail("probabilities.temperature", "must be positive");
  return out;
}

}  // namespace detail

Classifier loadClassifier(const std::string& path) {
  std::unique_ptr<ClassifierKind> c = makeClassifier(path);
  auto* mlp = dynamic_cast<Classifier*>(c.get());
  if (!mlp)
    throw ModelError(path + ": field 'kind': is '" + c->kind() + "', not rprop_mlp (read it with makeClassifier)");
  return std::move(*mlp);
}

Eigen::VectorXd DetectorBank::evaluate(const cv::Mat& x) const {
  if (x.rows != substrate_size || x.cols != substrate_size || x.type() != CV_32F) {
    std::ostringstream s;
    s << source << ": the detectors take a " << substrate_size << " x " << substrate_size
      << " float matrix, got " << x.rows << " x " << x.cols << " (type " << x.type() << ")";
    throw InputError(s.str());
  }
  const cv::Mat cont = x.isContinuous() ? x : x.clone();
  const Eigen::Map<const Eigen::VectorXf> in(cont.ptr<float>(), static_cast<Eigen::Index>(cont.total()));
  const Eigen::VectorXd xd = in.cast<double>();
  requireFinite(xd, "detector input");
  return (weights * xd + bias).array().tanh().matrix();
}

Eigen::VectorXd Classifier::outputs(const Eigen::VectorXd& x) const {
  Eigen::VectorXd v = input_a.cwiseProduct(ownInputs(x)) + input_b;
  for (const Layer& l : layers) {
    Eigen::VectorXd u = l.weights * v + l.bias;
    if (l.activation == Layer::Activation::SigmoidSym) {
      // OpenCV SIGMOID_SYM: beta * (1 - e^{-alpha u}) / (1 + e^{-alpha u}) == beta * tanh(alpha u / 2);
      // the tanh form does not overflow for large |u|.
      u = l.beta * (0.5 * l.alpha * u).array().tanh();
    }
    v = std::move(u);
  }
  return output_a.cwiseProduct(v) + output_b;
}

Eigen::VectorXd Classifier::probabilities(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd o = temperature * outputs(x);
  // Finite weights can still overflow (output_scale 1e308): inf - inf in the softmax gave NaN probabilities that
  // were published as a classification.
  requireFinite(o, source + ": classifier outputs times the temperature (output_scale or temperature too large)");
  const Eigen::VectorXd e = (o.array() - o.maxCoeff()).exp();
  return e / e.sum();
}

void checkModel(const DetectorBank& bank, const ClassifierKind& c, const std::vector<std::string>& expected_names,
                int expected_size) {
  if (c.uses_sequence) {
    // reads the sequence, not the bank's outputs: nothing to match but the sequence's width
    if (c.inputs != kSequenceColumns)
      throw ModelError(c.source + ": field 'inputs': the classifier reads sequences of " + std::to_string(c.inputs) +
                       " columns, but encoded sequences have " + std::to_string(kSequenceColumns));
  } else if (!c.uses_detectors && c.inputs != c.pose_summary.size()) {
    throw ModelError(c.source + ": field 'inputs': the model reads the pose summary alone, of " +
                     std::to_string(c.pose_summary.size()) + " values, but says inputs " + std::to_string(c.inputs));
  }
  if (c.uses_detectors && c.inputs != bank.size() + c.pose_summary.size()) {
    std::ostringstream s;
    s << c.source << ": field 'inputs': the classifier takes " << c.inputs << " inputs (" << c.pose_summary.size()
      << " of them the pose summary) but " << bank.source << " holds " << bank.size()
      << " detectors: they were not trained together";
    throw ModelError(s.str());
  }
  if (expected_size > 0 && expected_size != bank.substrate_size) {
    std::ostringstream s;
    s << bank.source << ": field 'substrate_size': the model is for S = " << bank.substrate_size
      << " but the configuration expects S = " << expected_size;
    throw ModelError(s.str());
  }
  if (!expected_names.empty() && expected_names != c.class_names) {
    std::ostringstream s;
    s << c.source << ": field 'class_names': the model knows [";
    for (std::size_t i = 0; i < c.class_names.size(); ++i) s << (i ? ", " : "") << c.class_names[i];
    s << "] but the configuration expects [";
    for (std::size_t i = 0; i < expected_names.size(); ++i) s << (i ? ", " : "") << expected_names[i];
    s << "] (same names, same order)";
    throw ModelError(s.str());
  }
}

Recogniser::Recogniser(AffinityParams params, DetectorBank bank, std::shared_ptr<const ClassifierKind> classifier,
                       int min_frames)
    : params_(params), bank_(std::move(bank)), classifier_(std::move(classifier)), min_frames_(min_frames) {
  if (!classifier_) throw ModelError("Recogniser: no classifier");
  checkModel(bank_, *classifier_);
}

Classification Recogniser::classify(const common::FeatureGraphSequence& sequence) const {
  if (sequence.empty()) throw InputError("the segment holds no feature graphs (empty segment)");
  if (static_cast<int>(sequence.size()) < min_frames_) {
    throw InputError("the segment holds " + std::to_string(sequence.size()) + " feature graph(s), fewer than " +
                     "min_frames = " + std::to_string(min_frames_) +
                     ": its affinity matrix has no temporal pattern to classify");
  }
  const cv::Mat affinity = affinityMatrix(sequence, params_);
  const bool needs_sequence = classifier_->pose_summary.size() || classifier_->uses_sequence;
  return classifyMatrix(affinity, needs_sequence ? encodeSequence(sequence) : cv::Mat());
}

Classification Recogniser::classifyMatrix(const cv::Mat& affinity, const cv::Mat& encoded) const {
  Classification out;
  out.affinity = affinity;
  out.preprocessed = preprocess(affinity, bank_.substrate_size, bank_.preprocessing);
  out.detector_outputs = bank_.evaluate(out.preprocessed);
  Eigen::VectorXd x = out.detector_outputs;
  if (classifier_->uses_sequence && encoded.empty())
    throw InputError(classifier_->source + ": classifier kind " + classifier_->kind() +
                     " classifies the segment's sequence, not only its affinity matrix");
  if (classifier_->pose_summary.size()) {
    if (encoded.empty())
      throw InputError(classifier_->source + ": the model takes a pose summary, which needs the segment's sequence, "
                                            "not only its affinity matrix");
    out.pose_summary = poseSummary(encoded, classifier_->pose_summary);
    x.conservativeResize(x.size() + out.pose_summary.size());
    x.tail(out.pose_summary.size()) = out.pose_summary;
  }
  const Eigen::VectorXd p =
      classifier_->uses_sequence ? classifier_->sequenceProbabilities(encoded) : classifier_->probabilities(x);
  out.class_names = classifier_->class_names;
  out.probabilities.assign(p.data(), p.data() + p.size());
  Eigen::Index best = 0;
  p.maxCoeff(&best);
  out.label = classifier_->class_names[best];
  out.confidence = p[best];
  return out;
}

}  // namespace gesture_learning::recognition
