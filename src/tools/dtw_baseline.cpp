// dtw_baseline: the DTW 1-nearest-neighbour baseline (GRT's standard method) over a dataset's feature-graph
// sequences (sequences/<stem>.yaml, docs/RECOGNITION.md). With a split column in labels.csv it trains on `train`
// and tests on `test`; without one it runs leave-one-out. Prints each prediction and the accuracy.
//   rosrun gesture_learning dtw_baseline <dataset_dir> [--config config/recognition.yaml] [--band F] [--quiet]
//                                        [--distances]   (also print every pairwise DTW distance, %.17g)
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/sequences.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace rec = gesture_learning::recognition;

int main(int argc, char** argv) {
  std::string folder, config;
  double band = -1;
  bool quiet = false, distances = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) config = argv[++i];
    else if (a == "--band" && i + 1 < argc) band = std::atof(argv[++i]);
    else if (a == "--quiet") quiet = true;
    else if (a == "--distances") distances = true;
    else if (a == "-h" || a == "--help") {
      std::printf("usage: dtw_baseline <dataset_dir> [--config recognition.yaml] [--band F] [--quiet] [--distances]\n");
      return 0;
    } else if (folder.empty() && a[0] != '-') folder = a;
    else {
      std::fprintf(stderr, "dtw_baseline: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (folder.empty()) {
    std::fprintf(stderr, "usage: dtw_baseline <dataset_dir> [--config recognition.yaml] [--band F] [--quiet] [--distances]\n");
    return 2;
  }
  try {
    if (band <= 0) band = config.empty() ? 0.2 : rec::loadRecognitionConfig(config).dtw_band_fraction;
    const rec::SequenceSet set = rec::readSequenceSet(folder);
    if (distances)
      for (std::size_t i = 0; i < set.files.size(); ++i)
        for (std::size_t k = 0; k < set.files.size(); ++k)
          std::printf("distance\t%s\t%s\t%.17g\n", set.files[i].c_str(), set.files[k].c_str(),
                      rec::dtwDistance(set.sequences[i], set.sequences[k], band));
    bool has_split = false;
    for (const auto& s : set.splits) has_split |= !s.empty();
    int correct = 0, total = 0;
    for (std::size_t i = 0; i < set.files.size(); ++i) {
      if (has_split && set.splits[i] != "test") continue;
      std::vector<cv::Mat> train;
      std::vector<std::string> labels;
      for (std::size_t k = 0; k < set.files.size(); ++k) {
        if (k == i || (has_split && set.splits[k] != "train")) continue;
        train.push_back(set.sequences[k]);
        labels.push_back(set.labels[k]);
      }
      if (train.empty()) throw rec::InputError(folder + ": no training sequences");
      const std::string predicted = rec::dtw1nnPredict(train, labels, {set.sequences[i]}, band)[0];
      ++total;
      correct += predicted == set.labels[i];
      if (!quiet) std::printf("%s\t%s\t%s\n", set.files[i].c_str(), set.labels[i].c_str(), predicted.c_str());
    }
    if (total == 0) throw rec::InputError(folder + ": nothing to test (no 'test' entries)");
    std::printf("dtw_1nn accuracy %.4f (%d / %d, %s, band %.2f)\n", static_cast<double>(correct) / total, correct,
                total, has_split ? "train/test split" : "leave-one-out", band);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtw_baseline: %s\n", e.what());
    return 1;
  }
}
