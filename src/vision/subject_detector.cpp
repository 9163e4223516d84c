#include "gesture_learning/vision/subject_detector.h"

#include "gesture_learning/common/text_file.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace gesture_learning::vision {

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

namespace {

cv::Point2d centre(const cv::Rect2d& r) { return {r.x + r.width / 2, r.y + r.height / 2}; }

cv::Rect2d blend(const cv::Rect2d& old_box, const cv::Rect2d& new_box, double a) {
  return {old_box.x + a * (new_box.x - old_box.x), old_box.y + a * (new_box.y - old_box.y),
          old_box.width + a * (new_box.width - old_box.width), old_box.height + a * (new_box.height - old_box.height)};
}

cv::Rect clipped(const cv::Rect2d& r, const cv::Size& size) {
  cv::Rect i(static_cast<int>(std::floor(r.x)), static_cast<int>(std::floor(r.y)), static_cast<int>(std::ceil(r.width)),
             static_cast<int>(std::ceil(r.height)));
  return i & cv::Rect(0, 0, size.width, size.height);
}

// Greedy non-maximum suppression; each kept box is refined to the score-weighted mean of the boxes it absorbed,
// which localises better than the detector's window stride.
std::vector<Candidate> suppress(std::vector<Candidate> c) {
  std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<Candidate> kept;
  std::vector<bool> used(c.size(), false);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (used[i]) continue;
    double wsum = 0, x = 0, y = 0, w = 0, h = 0;
    const double floor_score = c[i].score - 1.0;  // weights relative to the best, all positive
    for (std::size_t j = i; j < c.size(); ++j) {
      if (used[j] || iou(c[i].box, c[j].box) < 0.45) continue;
      used[j] = true;
      const double wt = std::max(1e-3, c[j].score - floor_score);
      wsum += wt, x += wt * c[j].box.x, y += wt * c[j].box.y, w += wt * c[j].box.width, h += wt * c[j].box.height;
    }
    kept.push_back({{x / wsum, y / wsum, w / wsum, h / wsum}, c[i].score});
  }
  return kept;
}

}  // namespace

// --- tracking front end ----------------------------------------------------------------------------------------
SubjectDetector::SubjectDetector(DetectorOptions options) : options_(std::move(options)) {}

void SubjectDetector::reset() {
  have_ = false;
  last_ = {};
  frame_ = 0;
  last_full_ = -1000000;
}

cv::Rect2d SubjectDetector::inferredTorso(const cv::Rect2d& head) const {
  const double h = head.height;
  const double w = options_.torso_width_ratio * h, th = options_.torso_height_ratio * h;
  const cv::Point2d c = centre(head);
  return {c.x - w / 2, head.y + h + options_.torso_offset_ratio * h, w, th};
}

int SubjectDetector::countCircles(const cv::Mat& grey, const cv::Rect2d& box) const {
  const cv::Rect r = clipped(box, grey.size());
  if (r.width < 8 || r.height < 8) return 0;
  std::vector<cv::Vec3f> circles;
  const double h = r.height;
  cv::HoughCircles(grey(r), circles, cv::HOUGH_GRADIENT, 1, std::max(2.0, h / 5), 100, 10,
                   std::max(1, static_cast<int>(0.04 * h)), std::max(2, static_cast<int>(0.2 * h)));
  return static_cast<int>(circles.size());
}

std::optional<Candidate> SubjectDetector::choose(const std::vector<Candidate>& candidates, const cv::Mat& grey,
                                                 bool acquiring) {
  for (const Candidate& c : candidates) {  // best first
    if (have_) {
      const cv::Point2d d = centre(c.box) - centre(last_.head);
      if (std::hypot(d.x, d.y) > options_.max_jump * last_.head.height) continue;
    }
    if (options_.hough_min_circles > 0 && countCircles(grey, c.box) < options_.hough_min_circles) continue;
    if (acquiring && options_.require_torso && detectsTorso() && !findTorso(grey, c.box)) continue;
    return c;
  }
  return std::nullopt;
}

SubjectDetection SubjectDetector::detect(const cv::Mat& grey) {
  CV_Assert(grey.type() == CV_8UC1);
  ++frame_;
  const DetectorOptions& o = options_;
  const double W = grey.cols, H = grey.rows;
  const cv::Rect region = clipped({W * o.head_region_left, H * o.head_region_top,
                                   W * (o.head_region_right - o.head_region_left),
                                   H * (o.head_region_bottom - o.head_region_top)},
                                  grey.size());
  SubjectDetection out;
  std::optional<Candidate> best;
  bool full = !have_ || (o.redetect_every > 0 && frame_ - last_full_ >= o.redetect_every);
  if (!full) {
    const cv::Rect2d& h = last_.head;
    const double m = o.track_margin * h.height;
    const cv::Rect roi = clipped({h.x - m, h.y - m, h.width + 2 * m, h.height + 2 * m}, grey.size());
    best = choose(findHeads(grey, roi, h.height / 1.3, h.height * 1.3), grey, false);
    if (!best) full = true;
  }
  if (full) {
    best = choose(findHeads(grey, region, o.min_head_fraction * H, o.max_head_fraction * H), grey, !have_);
    last_full_ = frame_;
    out.full_search = true;
  }
  if (!best) {
    if (have_ && last_.held_frames < o.hold_frames) {
      out = last_;
      out.full_search = full;
      ++out.held_frames;
      out.head_confidence *= 0.7;
      out.torso_confidence *= 0.7;
      last_ = out;
      return out;
    }
    have_ = false;
    return out;
  }
  out.found = true;
  const double a = have_ ? std::clamp(o.smoothing, 0.0, 1.0) : 1.0;
  out.head = have_ ? blend(last_.head, best->box, a) : best->box;
  out.head_confidence = confidenceOf(best->score);
  if (auto torso = findTorso(grey, out.head)) {
    out.torso = (have_ && !last_.torso_inferred) ? blend(last_.torso, torso->box, a) : torso->box;
    out.torso_confidence = confidenceOf(torso->score);
  } else {
    out.torso = inferredTorso(out.head);
    out.torso_inferred = true;
    out.torso_confidence = 0.5 * out.head_confidence;
  }
  have_ = true;
  last_ = out;
  return out;
}

// --- HOG + SVM ---------------------------------------------------------------------------------------------------
cv::HOGDescriptor HogSvmModel::descriptor() const {
  cv::HOGDescriptor hog(window, block, block_stride, cell, bins);
  if (!detector.empty()) hog.setSVMDetector(detector);
  return hog;
}

double HogSvmModel::score(const cv::Mat& patch) const {
  cv::Mat p = patch;
  if (p.size() != window) cv::resize(patch, p, window, 0, 0, cv::INTER_AREA);
  std::vector<float> d;
  descriptor().compute(p, d);
  double s = detector.back();
  for (std::size_t i = 0; i < d.size(); ++i) s += d[i] * detector[i];
  return s;
}

std::vector<Candidate> HogSvmModel::detect(const cv::Mat& grey, const cv::Rect& roi_in, double min_h, double max_h,
                                           double step, double min_score) const {
  std::vector<Candidate> all;
  const cv::Rect roi = roi_in & cv::Rect(0, 0, grey.cols, grey.rows);
  if (empty() || roi.area() == 0 || min_h <= 0) return all;
  cv::HOGDescriptor hog = descriptor();
  const cv::Mat src = grey(roi);
  step = std::max(1.02, step);
  for (double h = min_h; h <= max_h * 1.0001; h *= step) {
    const double f = window.height / h;
    const cv::Size scaled(static_cast<int>(std::lround(roi.width * f)), static_cast<int>(std::lround(roi.height * f)));
    if (scaled.width < window.width || scaled.height < window.height) continue;
    cv::Mat img;
    cv::resize(src, img, scaled, 0, 0, f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    std::vector<cv::Point> locations;
    std::vector<double> weights;
    hog.detect(img, locations, weights, min_score, block_stride, cv::Size(0, 0));
    for (std::size_t i = 0; i < locations.size(); ++i)
      all.push_back({{roi.x + locations[i].x / f, roi.y + locations[i].y / f, window.width / f, window.height / f},
                     weights[i]});
  }
  return suppress(std::move(all));
}

namespace {

void writeModel(cv::FileStorage& fs, const HogSvmModel& m) {
  fs << "{" << "window" << m.window << "cell" << m.cell << "block" << m.block << "block_stride" << m.block_stride
     << "bins" << m.bins << "threshold" << m.threshold << "score_scale" << m.score_scale << "detector"
     << m.detector << "}";
}

HogSvmModel readModel(const cv::FileNode& n, const std::string& part, const std::string& path) {
  HogSvmModel m;
  m.part = part;
  if (n.empty()) return m;
  auto need = [&](const char* key) {
    if (n[key].empty()) throw std::runtime_error(path + ": " + part + "/" + key + " is missing");
    return n[key];
  };
  need("window") >> m.window;
  need("cell") >> m.cell;
  need("block") >> m.block;
  need("block_stride") >> m.block_stride;
  need("bins") >> m.bins;
  need("threshold") >> m.threshold;
  if (!n["score_scale"].empty()) n["score_scale"] >> m.score_scale;
  need("detector") >> m.detector;
  // the HOG layout, checked before OpenCV sizes anything by it (its own checks are assertions)
  const auto inRange = [](const cv::Size& v, int lo, int hi) {
    return v.width >= lo && v.height >= lo && v.width <= hi && v.height <= hi;
  };
  if (!inRange(m.window, 8, 512) || !inRange(m.block, 2, 512) || !inRange(m.cell, 1, 512) ||
      !inRange(m.block_stride, 1, 512) || m.block.width > m.window.width || m.block.height > m.window.height ||
      m.block.width % m.cell.width || m.block.height % m.cell.height ||
      (m.window.width - m.block.width) % m.block_stride.width ||
      (m.window.height - m.block.height) % m.block_stride.height || m.bins < 1 || m.bins > 64)
    throw std::runtime_error(path + ": " + part + ": window, block, block_stride, cell or bins is not a HOG layout "
                             "(window 8..512 px, block within it and a multiple of cell, stride dividing the rest)");
  if (!std::isfinite(m.threshold) || !std::isfinite(m.score_scale))
    throw std::runtime_error(path + ": " + part + "/threshold and score_scale must be finite");
  for (float v : m.detector)
    if (!std::isfinite(v)) throw std::runtime_error(path + ": " + part + "/detector holds NaN or infinite values");
  const std::size_t expected = m.descriptor().getDescriptorSize() + 1;
  if (m.detector.size() != expected)
    throw std::runtime_error(path + ": " + part + "/detector has " + std::to_string(m.detector.size()) +
                             " values, the HOG layout needs " + std::to_string(expected));
  return m;
}

}  // namespace

void HogSvmDetectorFile::save(const std::string& path) const {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot write detector file");
  fs << "format" << "gesture_learning/hog_svm_subject_detector 1";
  fs << "trained_on" << trained_on;
  fs << "torso_width_ratio" << torso_width_ratio << "torso_height_ratio" << torso_height_ratio
     << "torso_offset_ratio" << torso_offset_ratio;
  fs << "head";
  writeModel(fs, head);
  if (!torso.empty()) {
    fs << "torso";
    writeModel(fs, torso);
  }
}

HogSvmDetectorFile HogSvmDetectorFile::load(const std::string& path) {
  std::string text;
  try {
    text = common::readTextFile(path);
  } catch (const common::TextFileError& e) {
    throw std::runtime_error(std::string(e.what()) + " (detector file)");
  }
  // FileStorage parses YAML and XML by recursion: only YAML (what train_subject_detector writes) is read, checked
  // for nesting first (text_file.h).
  if (text.rfind("%YAML", 0) != 0) throw std::runtime_error(path + ": not a detector file (no %YAML header)");
  const std::string nesting = common::nestingProblem(text);
  if (!nesting.empty()) throw std::runtime_error(path + ": not a detector file (" + nesting + ")");
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const std::exception& e) {  // cv::Exception, and std::length_error for some malformed tags
    throw std::runtime_error(path + ": not a detector file (" + e.what() + ")");
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot open detector file");
  try {  // FileStorage throws cv::Exception for a field of the wrong kind: named with the file
    return readDetectorFile(fs, path);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": not a detector file (" + e.msg + ")");
  }
}

HogSvmDetectorFile HogSvmDetectorFile::readDetectorFile(const cv::FileStorage& fs, const std::string& path) {
  std::string format;
  fs["format"] >> format;
  if (format.rfind("gesture_learning/hog_svm_subject_detector", 0) != 0)
    throw std::runtime_error(path + ": field 'format' is '" + format +
                             "', expected 'gesture_learning/hog_svm_subject_detector 1'");
  HogSvmDetectorFile f;
  fs["trained_on"] >> f.trained_on;
  if (!fs["torso_width_ratio"].empty()) fs["torso_width_ratio"] >> f.torso_width_ratio;
  if (!fs["torso_height_ratio"].empty()) fs["torso_height_ratio"] >> f.torso_height_ratio;
  if (!fs["torso_offset_ratio"].empty()) fs["torso_offset_ratio"] >> f.torso_offset_ratio;
  if (!(f.torso_width_ratio >= 0 && f.torso_width_ratio <= 10 && f.torso_height_ratio >= 0 &&
        f.torso_height_ratio <= 10 && std::isfinite(f.torso_offset_ratio)))
    throw std::runtime_error(path + ": torso_width_ratio and torso_height_ratio must be in [0, 10], "
                             "torso_offset_ratio finite");
  f.head = readModel(fs["head"], "head", path);
  if (f.head.empty()) throw std::runtime_error(path + ": field 'head' is missing");
  f.torso = readModel(fs["torso"], "torso", path);
  return f;
}

HogSvmModel trainHogSvm(const std::vector<LabelledImage>& images, const std::string& part, const TrainOptions& o,
                        TrainReport* report) {
  const bool head = part == "head";
  if (!head && part != "torso") throw std::invalid_argument("trainHogSvm: part must be 'head' or 'torso', got " + part);
  auto boxesOf = [&](const LabelledImage& li) -> const std::vector<cv::Rect2d>& { return head ? li.heads : li.torsos; };
  std::vector<double> aspects, heights;
  for (const auto& li : images)
    for (const auto& b : boxesOf(li)) aspects.push_back(b.width / b.height), heights.push_back(b.height);
  if (aspects.empty()) throw std::invalid_argument("trainHogSvm: no " + part + " boxes in the training images");
  std::nth_element(aspects.begin(), aspects.begin() + aspects.size() / 2, aspects.end());
  const double aspect = aspects[aspects.size() / 2];

  HogSvmModel m;
  m.part = part;
  m.cell = {o.cell, o.cell};
  m.block = {2 * o.cell, 2 * o.cell};
  m.block_stride = m.cell;
  const int wh = std::max(2 * o.cell, o.window_height / o.cell * o.cell);
  const int ww = std::max(2 * o.cell, static_cast<int>(std::lround(wh * aspect / o.cell)) * o.cell);
  m.window = {ww, wh};
  cv::HOGDescriptor hog = m.descriptor();

  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  cv::Mat samples;
  std::vector<int> labels;
  auto add = [&](const cv::Mat& grey, const cv::Rect2d& box, int label, bool flip) {
    const cv::Rect r = clipped(box, grey.size());
    if (r.width < 4 || r.height < 4 || r.area() < 0.8 * box.area()) return false;
    cv::Mat patch;
    cv::resize(grey(r), patch, m.window, 0, 0, cv::INTER_AREA);
    if (flip) cv::flip(patch, patch, 1);
    std::vector<float> d;
    hog.compute(patch, d);
    samples.push_back(cv::Mat(d, true).reshape(1, 1));
    labels.push_back(label);
    return true;
  };
  auto overlapsAny = [&](const LabelledImage& li, const cv::Rect2d& r) {
    for (const auto& b : boxesOf(li))
      if (iou(b, r) > 0.3) return true;
    return false;
  };
  int positives = 0, negatives = 0;
  for (const auto& li : images) {
    for (const auto& b : boxesOf(li)) {
      positives += add(li.grey, b, 1, false);
      positives += add(li.grey, b, 1, true);  // robots and people are left-right symmetric
      for (int j = 0; j < o.jitter_per_positive; ++j) {
        const double s = 1 + 0.06 * u(rng);
        const cv::Rect2d jb(b.x + 0.05 * b.width * u(rng) + b.width * (1 - s) / 2,
                            b.y + 0.05 * b.height * u(rng) + b.height * (1 - s) / 2, b.width * s, b.height * s);
        positives += add(li.grey, jb, 1, u01(rng) < 0.5);
      }
    }
    // The other part is a hard negative by construction (thesis: head negatives included torso clips).
    for (const auto& b : head ? li.torsos : li.heads) negatives += add(li.grey, b, -1, false);
    const double hmed = boxesOf(li).empty() ? li.grey.rows * 0.2 : boxesOf(li)[0].height;
    for (int k = 0, tries = 0; k < o.negatives_per_image && tries < 20 * o.negatives_per_image; ++tries) {
      const double h = hmed * std::exp(u(rng) * 0.9);
      const double w = h * aspect;
      const cv::Rect2d r(u01(rng) * (li.grey.cols - w), u01(rng) * (li.grey.rows - h), w, h);
      if (r.x < 0 || r.y < 0 || overlapsAny(li, r)) continue;
      if (add(li.grey, r, -1, false)) ++k, ++negatives;
    }
  }
  auto train = [&]() {
    cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
    svm->setType(cv::ml::SVM::C_SVC);
    svm->setKernel(cv::ml::SVM::LINEAR);
    svm->setC(o.svm_c);
    svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 20000, 1e-6));
    svm->train(samples, cv::ml::ROW_SAMPLE, cv::Mat(labels, true));
    const cv::Mat sv = svm->getSupportVectors();  // linear kernel: one compressed vector
    cv::Mat alpha, svidx;
    const double rho = svm->getDecisionFunction(0, alpha, svidx);
    m.detector.assign(sv.ptr<float>(0), sv.ptr<float>(0) + sv.cols);
    m.detector.push_back(static_cast<float>(-rho));
    // OpenCV's sign convention depends on the label order; make positives score high.
    double pos = 0, neg = 0;
    int np = 0, nn = 0;
    for (int i = 0; i < samples.rows; ++i) {
      double s = m.detector.back();
      const float* x = samples.ptr<float>(i);
      for (int j = 0; j < samples.cols; ++j) s += x[j] * m.detector[j];
      (labels[i] > 0 ? pos : neg) += s;
      (labels[i] > 0 ? np : nn) += 1;
    }
    if (pos / std::max(1, np) < neg / std::max(1, nn))
      for (float& w : m.detector) w = -w;
  };
  train();
  int hard = 0;
  for (int round = 0; round < o.hard_negative_rounds; ++round) {
    for (const auto& li : images) {
      const double hmed = boxesOf(li).empty() ? li.grey.rows * 0.2 : boxesOf(li)[0].height;
      for (const Candidate& c : m.detect(li.grey, {0, 0, li.grey.cols, li.grey.rows}, hmed / 1.6, hmed * 1.6, 1.15, 0.0))
        if (!overlapsAny(li, c.box) && add(li.grey, c.box, -1, false)) ++hard;
      if (hard > 4000) break;
    }
    if (hard == 0) break;
    train();
  }
  // Calibration for confidences: the spread of positive scores.
  std::vector<double> pos_scores;
  int correct = 0;
  for (int i = 0; i < samples.rows; ++i) {
    double s = m.detector.back();
    const float* x = samples.ptr<float>(i);
    for (int j = 0; j < samples.cols; ++j) s += x[j] * m.detector[j];
    if (labels[i] > 0) pos_scores.push_back(s);
    correct += (s >= m.threshold) == (labels[i] > 0);
  }
  std::sort(pos_scores.begin(), pos_scores.end());
  m.score_scale = std::max(0.05, pos_scores[pos_scores.size() / 2]);
  if (report) {
    report->positives = positives;
    report->negatives = negatives;
    report->hard_negatives = hard;
    report->train_accuracy = static_cast<double>(correct) / samples.rows;
  }
  return m;
}

HogSvmSubjectDetector::HogSvmSubjectDetector(DetectorOptions options, HogSvmDetectorFile models)
    : SubjectDetector(std::move(options)), models_(std::move(models)) {
  if (models_.head.empty()) throw std::runtime_error("HogSvmSubjectDetector: the detector file has no head model");
  useModelGeometry();
}

void HogSvmSubjectDetector::setOptions(DetectorOptions options) {
  options_ = std::move(options);
  useModelGeometry();
}

void HogSvmSubjectDetector::useModelGeometry() {
  if (models_.torso_width_ratio > 0) options_.torso_width_ratio = models_.torso_width_ratio;
  if (models_.torso_height_ratio > 0) options_.torso_height_ratio = models_.torso_height_ratio;
  if (models_.torso_offset_ratio > -1e8) options_.torso_offset_ratio = models_.torso_offset_ratio;
}

std::vector<Candidate> HogSvmSubjectDetector::findHeads(const cv::Mat& grey, const cv::Rect& roi, double min_h,
                                                        double max_h) {
  return models_.head.detect(grey, roi, min_h, max_h, options_.scale_step,
                            models_.head.threshold + options_.score_offset);
}

std::optional<Candidate> HogSvmSubjectDetector::findTorso(const cv::Mat& grey, const cv::Rect2d& head) {
  if (models_.torso.empty()) return std::nullopt;
  const cv::Rect2d expect = inferredTorso(head);
  const cv::Rect roi = clipped({expect.x - 0.5 * expect.width, expect.y - 0.35 * expect.height, 2.0 * expect.width,
                                1.7 * expect.height},
                               grey.size());
  auto hits = models_.torso.detect(grey, roi, expect.height / 1.3, expect.height * 1.3, options_.scale_step,
                                   models_.torso.threshold + options_.score_offset);
  if (hits.empty()) return std::nullopt;
  return hits.front();
}

double HogSvmSubjectDetector::confidenceOf(double score) const {
  return 1.0 / (1.0 + std::exp(-(score - models_.head.threshold) / models_.head.score_scale));
}

// --- Haar cascades -------------------------------------------------------------------------------------------------
CascadeSubjectDetector::CascadeSubjectDetector(DetectorOptions options) : SubjectDetector(std::move(options)) {
  if (!face_.load(options_.face_cascade))
    throw std::runtime_error("detector/face_cascade: cannot load cascade '" + options_.face_cascade + "'");
  if (!options_.upper_body_cascade.empty() && !upper_body_.load(options_.upper_body_cascade))
    throw std::runtime_error("detector/upper_body_cascade: cannot load cascade '" + options_.upper_body_cascade + "'");
}

std::vector<Candidate> CascadeSubjectDetector::findHeads(const cv::Mat& grey, const cv::Rect& roi, double min_h,
                                                         double max_h) {
  std::vector<cv::Rect> faces;
  std::vector<int> levels;
  std::vector<double> weights;
  const cv::Size mn(static_cast<int>(min_h), static_cast<int>(min_h)), mx(static_cast<int>(max_h) + 1,
                                                                          static_cast<int>(max_h) + 1);
  face_.detectMultiScale(grey(roi), faces, levels, weights, options_.scale_step, 3, 0, mn, mx, true);
  std::vector<Candidate> out;
  for (std::size_t i = 0; i < faces.size(); ++i)
    out.push_back({cv::Rect2d(faces[i].x + roi.x, faces[i].y + roi.y, faces[i].width, faces[i].height),
                   i < weights.size() ? weights[i] : 1.0});
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  return out;
}

std::optional<Candidate> CascadeSubjectDetector::findTorso(const cv::Mat& grey, const cv::Rect2d& head) {
  if (upper_body_.empty()) return std::nullopt;
  const cv::Rect2d expect = inferredTorso(head);
  // The stock upper-body cascade frames head and shoulders: search a region around both.
  const cv::Rect roi = clipped({expect.x - 0.5 * expect.width, head.y - head.height, 2 * expect.width,
                                expect.y + expect.height - head.y + 2 * head.height},
                               grey.size());
  std::vector<cv::Rect> bodies;
  upper_body_.detectMultiScale(grey(roi), bodies, 1.1, 2, 0, cv::Size(static_cast<int>(expect.width * 0.6),
                                                                     static_cast<int>(expect.width * 0.6)));
  if (bodies.empty()) return std::nullopt;
  const auto largest = *std::max_element(bodies.begin(), bodies.end(),
                                         [](const cv::Rect& a, const cv::Rect& b) { return a.area() < b.area(); });
  // Keep the torso part of the head-and-shoulders box: from below the head to the box bottom.
  cv::Rect2d b(largest.x + roi.x, largest.y + roi.y, largest.width, largest.height);
  const double top = std::max(b.y, head.y + head.height);
  return Candidate{{b.x, top, b.width, std::max(1.0, b.y + b.height - top)}, 1.0};
}

double CascadeSubjectDetector::confidenceOf(double score) const { return 1.0 / (1.0 + std::exp(-score)); }

std::unique_ptr<SubjectDetector> makeSubjectDetector(const DetectorOptions& options) {
  if (options.type == "haar") return std::make_unique<CascadeSubjectDetector>(options);
  if (options.type == "hog_svm") {
    if (options.hog_svm_file.empty())
      throw std::runtime_error("detector/hog_svm_file: empty; train one with train_subject_detector");
    return std::make_unique<HogSvmSubjectDetector>(options, HogSvmDetectorFile::load(options.hog_svm_file));
  }
  throw std::runtime_error("detector/type: '" + options.type + "' is neither 'hog_svm' nor 'haar'");
}

}  // namespace gesture_learning::vision
