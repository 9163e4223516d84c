// classify_dataset: runs the C++ recogniser (preprocessing from detectors.yaml, detector bank, classifier) over every
// affinity matrix of a dataset folder (and its sequences/<stem>.yaml when the model takes a pose summary or, like
// dtw_kernel, classifies the sequence itself) and prints CSV: file,label,predicted,<p_class...>; then the accuracy
// on stderr.
// The Python evaluation can compare its own inference with this output for the same model files.
// A dataset with labels the model cannot answer (a two-gesture model on a ten-gesture set) is refused, naming the
// labels, unless --allow-other-labels: then a warning, and those entries count as wrong.
//   rosrun gesture_learning classify_dataset <dataset_dir> <detectors.yaml> <classifier.yaml> [--split test]
#include "gesture_learning/common/cli.h"
#include "gesture_learning/common/dataset.h"
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/sequences.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <exception>
#include <string>

namespace rec = gesture_learning::recognition;

namespace {
const char* kUsage =
    "usage: classify_dataset <dataset_dir> <detectors.yaml> <classifier.yaml> [--split S] [--allow-other-labels]\n";
}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  if (argc < 4) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::string split;
  bool allow_other_labels = false;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--split" && i + 1 < argc) split = argv[++i];
    else if (a == "--allow-other-labels") allow_other_labels = true;
    else {
      std::fprintf(stderr, "classify_dataset: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  try {
    const auto ds = gesture_learning::common::readDataset(argv[1]);
    // Matrices, not sequences: min_frames (a sequence's length) never applies here; the default is passed.
    const rec::RecognitionConfig defaults;
    const rec::Recogniser r(defaults.affinity, rec::loadDetectorBank(argv[2]), rec::makeClassifier(argv[3]),
                            defaults.min_frames);
    const bool needs_sequences = r.classifier().pose_summary.size() > 0 || r.classifier().uses_sequence;
    const auto& classes = r.classifier().class_names;
    std::set<std::string> other;
    for (const auto& e : ds.entries)
      if ((split.empty() || e.split == split) && std::find(classes.begin(), classes.end(), e.label) == classes.end())
        other.insert(e.label);
    if (!other.empty()) {
      std::string names, known;
      for (const auto& l : other) names += (names.empty() ? "" : ", ") + l;
      for (const auto& l : classes) known += (known.empty() ? "" : ", ") + l;
      const std::string what = std::string(argv[1]) + "/labels.csv: labels the model " + argv[3] +
                               " does not have: " + names + " (its classes: " + known + ")";
      if (!allow_other_labels) throw rec::InputError(what + "; --allow-other-labels counts them as wrong");
      std::fprintf(stderr, "classify_dataset: warning: %s; counted as wrong\n", what.c_str());
    }
    std::printf("file,label,predicted");
    for (const auto& n : r.classifier().class_names) std::printf(",p_%s", n.c_str());
    std::printf("\n");
    int correct = 0, total = 0;
    for (std::size_t i = 0; i < ds.entries.size(); ++i) {
      if (!split.empty() && ds.entries[i].split != split) continue;
      rec::Classification c;
      try {
        cv::Mat encoded;
        if (needs_sequences) {
          const std::string& file = ds.entries[i].file;
          encoded = rec::readSequenceFile(ds.folder + "/sequences/" + file.substr(0, file.rfind('.')) + ".yaml");
        }
        c = r.classifyMatrix(ds.matrices[i], encoded);
      } catch (const rec::InputError& e) {
        throw rec::InputError(ds.folder + "/" + ds.entries[i].file + ": " + e.what());
      }
      std::printf("%s,%s,%s", ds.entries[i].file.c_str(), ds.entries[i].label.c_str(), c.label.c_str());
      for (double p : c.probabilities) std::printf(",%.17g", p);
      std::printf("\n");
      ++total;
      correct += c.label == ds.entries[i].label;
    }
    if (total == 0) throw rec::InputError(std::string(argv[1]) + ": no entries" + (split.empty() ? "" : " in split " + split));
    std::fprintf(stderr, "classify_dataset: accuracy %.4f (%d / %d)\n", static_cast<double>(correct) / total, correct,
                 total);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "classify_dataset: %s\n", e.what());
    return 1;
  }
}
