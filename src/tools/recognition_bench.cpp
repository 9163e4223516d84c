// recognition_bench: time from a finished segment (its feature graphs buffered) to class probabilities, i.e.
// affinity matrix + resize/normalisation + detector bank + classifier, with a random model of D detectors.
// Prints one JSON object per substrate size: {"S": .., "kind": .., "frames": .., "detectors": .., "median_ms": .., ...}.
// --kind picks the classifier kind (classifier.h): rprop_mlp (a D-20-4 network), lda (a 4 x D linear function) or
// dtw_kernel (--prototypes random training sequences of --dtw-frames rows, 4 classes, band --dtw-band).
//   recognition_bench [--sizes 10,32] [--detectors 50] [--frames 60] [--repeats 300] [--seed 1] [--kind rprop_mlp]
//                     [--prototypes 200] [--dtw-frames 20] [--dtw-band 0.2]
#include "gesture_learning/common/cli.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/sequences.h"
#include "gesture_learning/recognition/synthetic.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace rec = gesture_learning::recognition;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct DtwShape {
  int prototypes = 200, frames = 20;
  double band = 0.2;
};

rec::Recogniser randomModel(int s, int d, int hidden, int classes, std::uint32_t seed, const std::string& kind,
                            const DtwShape& dtw) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto fill = [&](Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXd m(r, c);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
    return m;
  };
  rec::DetectorBank bank;
  bank.source = "random bank";
  bank.substrate_size = s;
  bank.weights = fill(d, s * s);
  bank.bias = fill(d, 1).col(0);
  if (kind == "dtw_kernel") {
    auto k = std::make_shared<rec::DtwKernelClassifier>();
    k->source = "random classifier";
    for (int c = 0; c < classes; ++c) k->class_names.push_back("class" + std::to_string(c));
    k->inputs = rec::kSequenceColumns;
    k->frames = dtw.frames;
    k->band_fraction = dtw.band;
    k->column_a = Eigen::VectorXd::Ones(rec::kSequenceColumns);
    k->column_b = Eigen::VectorXd::Zero(rec::kSequenceColumns);
    k->sigma = 1.0;
    for (int p = 0; p < dtw.prototypes; ++p) {
      cv::Mat m(dtw.frames, rec::kSequenceColumns, CV_32F);
      for (int i = 0; i < m.rows * m.cols; ++i) m.ptr<float>()[i] = static_cast<float>(u(rng));
      k->prototypes.push_back(m);
      k->prototypes_double.push_back(rec::toSequenceMatrix(m));
      k->prototype_labels.push_back(k->class_names[p % classes]);
    }
    k->coef = fill(classes, dtw.prototypes);
    k->intercept = fill(classes, 1).col(0);
    return rec::Recogniser(rec::AffinityParams{}, bank, k, 2);
  }
  if (kind == "lda") {
    auto l = std::make_shared<rec::LdaClassifier>();
    l->source = "random classifier";
    for (int k = 0; k < classes; ++k) l->class_names.push_back("class" + std::to_string(k));
    l->inputs = d;
    l->input_a = Eigen::VectorXd::Ones(d);
    l->input_b = Eigen::VectorXd::Zero(d);
    l->coef = fill(classes, d);
    l->intercept = fill(classes, 1).col(0);
    return rec::Recogniser(rec::AffinityParams{}, bank, l, 2);
  }
  rec::Classifier c;
  c.source = "random classifier";
  for (int k = 0; k < classes; ++k) c.class_names.push_back("class" + std::to_string(k));
  c.inputs = d;
  c.input_a = Eigen::VectorXd::Ones(d);
  c.input_b = Eigen::VectorXd::Zero(d);
  rec::Layer h{rec::Layer::Activation::SigmoidSym, 2.0 / 3.0, 1.7159, fill(hidden, d), fill(hidden, 1).col(0)};
  rec::Layer o{rec::Layer::Activation::SigmoidSym, 2.0 / 3.0, 1.7159, fill(classes, hidden), fill(classes, 1).col(0)};
  c.layers = {h, o};
  c.output_a = Eigen::VectorXd::Ones(classes);
  c.output_b = Eigen::VectorXd::Zero(classes);
  c.temperature = 5.0;
  return rec::Recogniser(rec::AffinityParams{}, bank, c, 2);
}


const char* kUsage = "usage: recognition_bench [--sizes 10,32] [--detectors 50] [--frames 60] [--repeats 300] "
                     "[--seed 1] [--kind rprop_mlp|lda|dtw_kernel] [--prototypes 200] [--dtw-frames 20] "
                     "[--dtw-band 0.2]\n";

}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  std::vector<int> sizes{10, 32};
  int detectors = 50, frames = 60, repeats = 300;
  std::uint32_t seed = 1;
  std::string kind = "rprop_mlp";
  DtwShape dtw;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--sizes") {
      sizes.clear();
      std::stringstream ss(v);
      std::string item;
      while (std::getline(ss, item, ',')) sizes.push_back(std::atoi(item.c_str()));
    } else if (a == "--detectors") detectors = std::atoi(v.c_str());
    else if (a == "--frames") frames = std::atoi(v.c_str());
    else if (a == "--repeats") repeats = std::atoi(v.c_str());
    else if (a == "--seed") seed = static_cast<std::uint32_t>(std::atoi(v.c_str()));
    else if (a == "--kind" && (v == "rprop_mlp" || v == "lda" || v == "dtw_kernel")) kind = v;
    else if (a == "--prototypes") dtw.prototypes = std::atoi(v.c_str());
    else if (a == "--dtw-frames") dtw.frames = std::atoi(v.c_str());
    else if (a == "--dtw-band") dtw.band = std::atof(v.c_str());
    else {
      std::fprintf(stderr, "recognition_bench: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (detectors < 1 || frames < 2 || repeats < 1 || sizes.empty() || dtw.prototypes < 1 || dtw.frames < 2 ||
      !(dtw.band > 0)) {
    std::fprintf(stderr, "recognition_bench: detectors >= 1, frames >= 2, repeats >= 1, sizes, prototypes >= 1, "
                         "dtw-frames >= 2 and dtw-band > 0 required\n");
    return 2;
  }
  const auto sequence = rec::syntheticGesture("hit", frames, 0.02, seed);
  for (int s : sizes) {
    if (s < 1) {
      std::fprintf(stderr, "recognition_bench: bad substrate size %d\n", s);
      return 2;
    }
    const rec::Recogniser r = randomModel(s, detectors, 20, 4, seed, kind, dtw);
    std::vector<double> total, affinity;
    double checksum = 0;
    for (int k = 0; k < repeats + 5; ++k) {  // 5 warm-up runs
      const auto t0 = std::chrono::steady_clock::now();
      const rec::Classification c = r.classify(sequence);
      const auto t1 = std::chrono::steady_clock::now();
      const cv::Mat m = rec::affinityMatrix(sequence, r.params());
      const auto t2 = std::chrono::steady_clock::now();
      checksum += c.confidence + m.at<float>(0, 1);
      if (k < 5) continue;
      total.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      affinity.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    std::printf("{\"S\": %d, \"kind\": \"%s\", \"frames\": %d, \"detectors\": %d, \"repeats\": %d, \"median_ms\": %.6f, "
                "\"affinity_median_ms\": %.6f, \"prototypes\": %d, \"dtw_frames\": %d, \"dtw_band\": %g, "
                "\"p90_ms\": %.6f, \"checksum\": %.6f}\n",
                s, kind.c_str(), frames, detectors, repeats, median(total), median(affinity),
                kind == "dtw_kernel" ? dtw.prototypes : 0, kind == "dtw_kernel" ? dtw.frames : 0, dtw.band,
                [&] { auto v = total; std::sort(v.begin(), v.end()); return v[v.size() * 9 / 10]; }(), checksum);
  }
  return 0;
}
