// train_subject_detector: trains the NAO subject detector (HOG + linear SVM for head and torso) from rendered
// camera views with ground-truth boxes, as written by the simulator's render_views (DIR/ground_truth.yaml + PNGs).
// Ground truth is used only as training labels here; at run time the detector sees pixels only.
//
//   train_subject_detector --out models/nao_detector.yaml [--window 24] [--cell 4] [--c 0.05] [--seed 1]
//       [--min-height 8] [--every 1] DIR...
// Exits non-zero on error.
#include "gesture_learning/common/cli.h"
#include "gesture_learning/vision/subject_detector.h"

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

using namespace gesture_learning::vision;

namespace {

bool readBox(const YAML::Node& n, double min_height, cv::Rect2d* box) {
  if (!n || !n["visible"].as<bool>()) return false;
  *box = cv::Rect2d(n["x"].as<double>(), n["y"].as<double>(), n["width"].as<double>(), n["height"].as<double>());
  return box->height >= min_height;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

const char* kUsage = "usage: train_subject_detector --out FILE [--window 24] [--cell 4] [--c 0.05] [--seed 1] "
                     "[--min-height 8] [--every 1] DIR...\n"
                     "  DIR: views written by render_views (DIR/ground_truth.yaml + PNGs)\n";

}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  std::string out;
  std::vector<std::string> dirs;
  TrainOptions o;
  o.cell = 4;
  double min_height = 8;
  int every = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--out") out = next();
      else if (a == "--window") o.window_height = std::stoi(next());
      else if (a == "--cell") o.cell = std::stoi(next());
      else if (a == "--c") o.svm_c = std::stod(next());
      else if (a == "--seed") o.seed = static_cast<unsigned>(std::stoul(next()));
      else if (a == "--min-height") min_height = std::stod(next());
      else if (a == "--every") every = std::max(1, std::stoi(next()));
      else if (a.rfind("--", 0) == 0) throw std::runtime_error("unknown argument " + a);
      else dirs.push_back(a);
    } catch (const std::exception& e) {
      std::cerr << "train_subject_detector: " << e.what() << "\n";
      return 2;
    }
  }
  if (out.empty() || dirs.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  try {
    std::vector<LabelledImage> images;
    std::vector<double> width_ratio, height_ratio, offset_ratio;
    int index = 0;
    for (const std::string& dir : dirs) {
      const std::string gt_path = dir + "/ground_truth.yaml";
      YAML::Node gt;
      try {
        gt = YAML::LoadFile(gt_path);
      } catch (const std::exception& e) {
        throw std::runtime_error(gt_path + ": " + e.what());
      }
      if (!gt["frames"]) throw std::runtime_error(gt_path + ": field 'frames' is missing");
      for (const auto& f : gt["frames"]) {
        if (index++ % every) continue;
        LabelledImage li;
        const std::string path = dir + "/" + f["image"].as<std::string>();
        li.grey = cv::imread(path, cv::IMREAD_GRAYSCALE);
        if (li.grey.empty()) throw std::runtime_error(path + ": cannot read image (listed in " + gt_path + ")");
        cv::Rect2d head, torso;
        const bool h = readBox(f["head"], min_height, &head), t = readBox(f["torso"], min_height, &torso);
        if (h) li.heads.push_back(head);
        if (t) li.torsos.push_back(torso);
        if (h && t) {
          width_ratio.push_back(torso.width / head.height);
          height_ratio.push_back(torso.height / head.height);
          offset_ratio.push_back((torso.y - (head.y + head.height)) / head.height);
        }
        images.push_back(std::move(li));  // images without the subject still give negatives
      }
    }
    HogSvmDetectorFile file;
    TrainReport hr, tr;
    file.head = trainHogSvm(images, "head", o, &hr);
    file.torso = trainHogSvm(images, "torso", o, &tr);
    file.torso_width_ratio = median(width_ratio);
    file.torso_height_ratio = median(height_ratio);
    file.torso_offset_ratio = offset_ratio.empty() ? -1e9 : median(offset_ratio);
    file.trained_on = std::to_string(images.size()) + " rendered views from";
    for (const auto& d : dirs) file.trained_on += " " + d.substr(d.find_last_of('/') + 1);
    if (file.trained_on.size() > 400) file.trained_on = file.trained_on.substr(0, 400) + " ...";
    file.save(out);
    std::cout << "train_subject_detector: " << images.size() << " images; head: " << hr.positives << " positives, "
              << hr.negatives << " negatives, " << hr.hard_negatives << " hard negatives, training accuracy "
              << hr.train_accuracy << "; torso: " << tr.positives << " positives, training accuracy "
              << tr.train_accuracy << "; torso/head ratios w " << file.torso_width_ratio << " h "
              << file.torso_height_ratio << " offset " << file.torso_offset_ratio << " -> " << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "train_subject_detector: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
