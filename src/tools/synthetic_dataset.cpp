// synthetic_dataset: writes a dataset folder (affinity matrices, labels.csv, sequences/) from synthetic feature-graph
// sequences through the same writer the extraction tool uses; for trying the evolution and evaluation tools before
// perception output exists. Not a substitute for recorded gestures.
//   synthetic_dataset <folder> [--gestures hit,hug,wave] [--trials 10] [--frames 30] [--noise 0.03] [--seed 1]
//                    [--test-fraction 0] [--config config/recognition.yaml]
#include "gesture_learning/common/cli.h"
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/sequences.h"
#include "gesture_learning/recognition/synthetic.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>

namespace rec = gesture_learning::recognition;

namespace {
const char* kUsage = "usage: synthetic_dataset <folder> [--gestures hit,hug,wave] [--trials N] [--frames N] "
                     "[--noise SD] [--seed S] [--test-fraction F] [--config recognition.yaml]\n";
}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  if (argc < 2 || std::string(argv[1]).rfind("-", 0) == 0) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string folder = argv[1];
  std::string gestures = "hit,hug,wave", config;
  int trials = 10, frames = 30;
  double noise = 0.03, test_fraction = 0;
  unsigned seed = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--gestures") gestures = v;
    else if (a == "--trials") trials = std::atoi(v.c_str());
    else if (a == "--frames") frames = std::atoi(v.c_str());
    else if (a == "--noise") noise = std::atof(v.c_str());
    else if (a == "--seed") seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (a == "--test-fraction") test_fraction = std::atof(v.c_str());
    else if (a == "--config") config = v;
    else {
      std::fprintf(stderr, "synthetic_dataset: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  try {
    const rec::AffinityParams params = config.empty() ? rec::AffinityParams{} : rec::loadRecognitionConfig(config).affinity;
    std::vector<rec::LabelledSequence> items;
    std::stringstream ss(gestures);
    std::string g;
    int gi = 0;
    while (std::getline(ss, g, ',')) {
      for (int t = 0; t < trials; ++t) {
        // Lengths vary by +-20 % so the matrices need resizing, as real segments do.
        const int n = std::max(2, frames + ((t * 7 + gi * 3) % 9 - 4) * frames / 20);
        const std::string split = test_fraction > 0 ? (t >= trials * (1.0 - test_fraction) ? "test" : "train") : "";
        char stem[128];
        std::snprintf(stem, sizeof stem, "%s_%03d", g.c_str(), t);
        items.push_back({stem, g, split, rec::syntheticGesture(g, n, noise, seed * 1000 + gi * 100 + t)});
      }
      ++gi;
    }
    rec::writeAffinityDataset(folder, items, params);
    std::printf("synthetic_dataset: %zu sequences written to %s\n", items.size(), folder.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "synthetic_dataset: %s\n", e.what());
    return 1;
  }
}
