// perception_bench: speed and accuracy of the perception stage; prints one JSON object (bench/perception.py
// merges it into bench/results.json).
//
//   perception_bench --speed [--frames 300] [--threads 0]
//       Whole stage (Perception::process) per 320x240 frame on a synthetic gesture sequence, with a HOG-SVM detector
//       trained on synthetic figures first (same code and window as the NAO detector), and, on the same frames,
//       one detectMultiScale of OpenCV's stock frontal-face cascade. --threads 0 = OpenCV runs sequentially.
//   perception_bench --eval --detector-file F [--every 1] DIR...
//       Detection IoU, false detections and LED colour on simulator renders (render_views --sequence dirs); each
//       (dir, viewer) is one tracked sequence.
//   perception_bench --segments LIST.yaml --detector-file F
//       Gesture segmentation on simulator sequences (idle render + gesture render + idle tail, see segmentEval).
// Looking, not measuring: GL_TRACE=1 prints the per-frame energy of --segments, GL_TRACE_DIR=DIR writes debug
// views there (every 5th frame of --segments, false heads of the robot-free frames of --eval).
#include "gesture_learning/common/cli.h"
#include "gesture_learning/vision/perception.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace gesture_learning::vision;
using Clock = std::chrono::steady_clock;

namespace {

PerceptionOptions g_options;  // --config (default: built-in defaults = config/perception.yaml)

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * v.size()))];
}

// CPU time of this thread, ms: on a shared machine, wall time also counts the time other processes had the core.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

HogSvmDetectorFile syntheticDetector() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<LabelledImage> images;
  for (int i = 0; i < 80; ++i) {
    SyntheticScene scene(SceneOptions{{320, 240}, static_cast<std::uint32_t>(100 + i % 4), 2.0});
    const double head = 18 + 22 * u(rng);
    FigurePose pose = restPose(70 + 180 * u(rng), 30 + 2.15 * head + (150 - 2.15 * head) * u(rng), head);
    pose = gesturePose(pose, static_cast<int>(3 * u(rng)), u(rng));
    FigureTruth t;
    LabelledImage li;
    cv::cvtColor(scene.render(pose, i, &t), li.grey, cv::COLOR_BGR2GRAY);
    li.heads = {t.head_box};
    li.torsos = {t.torso_box};
    images.push_back(li);
  }
  HogSvmDetectorFile f;
  TrainOptions o;
  o.cell = 4;
  f.head = trainHogSvm(images, "head", o);
  f.torso = trainHogSvm(images, "torso", o);
  return f;
}

int speed(int frames) {
  SyntheticScene scene;
  const FigurePose rest = restPose(160, 150, 30);
  std::vector<cv::Mat> images;
  for (int i = 0; i < frames; ++i) {
    const double t = std::fmod(i / 30.0, 5.0);  // 5 s cycles: 1 s still, 2 s gesture, 2 s still
    const int kind = (i / 150) % 3;
    images.push_back(scene.render(t >= 1 && t < 3 ? gesturePose(rest, kind, (t - 1) / 2) : rest, i));
  }
  PerceptionOptions o = g_options;
  Perception p(o, std::make_unique<HogSvmSubjectDetector>(o.detector, syntheticDetector()));
  std::vector<double> total, detect, motion, limbs, light, haar, cpu, haar_cpu;
  int found = 0, full = 0;
  for (int i = 0; i < frames; ++i) {
    const double c0 = threadCpuMs();
    const PerceptionResult r = p.process(images[i], false, i / 30.0, i);
    const double c1 = threadCpuMs();
    if (i < 30) continue;  // warm-up second: the background model is still learning
    cpu.push_back(c1 - c0);
    total.push_back(r.times.total);
    detect.push_back(r.times.detect);
    motion.push_back(r.times.motion);
    limbs.push_back(r.times.limbs);
    light.push_back(r.times.light);
    found += r.subject.found;
    full += r.subject.full_search;
  }
  cv::CascadeClassifier face;
  if (!face.load(DetectorOptions{}.face_cascade)) {
    std::cerr << "perception_bench: cannot load " << DetectorOptions{}.face_cascade << "\n";
    return 1;
  }
  cv::Mat grey;
  for (int i = 30; i < frames; ++i) {
    cv::cvtColor(images[i], grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Rect> faces;
    const double c0 = threadCpuMs();
    const auto t0 = Clock::now();
    face.detectMultiScale(grey, faces);
    haar.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    haar_cpu.push_back(threadCpuMs() - c0);
  }
  std::printf(
      "{\"ms_per_frame\": %.4f, \"mean_ms\": %.4f, \"p95_ms\": %.4f, \"detect_ms\": %.4f, \"motion_ms\": %.4f, "
      "\"limbs_ms\": %.4f, \"light_ms\": %.4f, \"ref_haar_face_ms_per_frame\": %.4f, \"frames\": %zu, "
      "\"subject_found_fraction\": %.4f, \"full_search_fraction\": %.4f, \"cpu_ms_per_frame\": %.4f, "
      "\"ref_haar_face_cpu_ms\": %.4f}\n",
      median(total), std::accumulate(total.begin(), total.end(), 0.0) / total.size(), percentile(total, 0.95),
      median(detect), median(motion), median(limbs), median(light), median(haar), total.size(),
      static_cast<double>(found) / total.size(), static_cast<double>(full) / total.size(), median(cpu),
      median(haar_cpu));
  return 0;
}

LedColour parseLed(const std::string& s) {
  return s == "red" ? LedColour::Red : s == "green" ? LedColour::Green : LedColour::Off;
}

int eval(const std::string& detector_file, const std::vector<std::string>& dirs, int every) {
  PerceptionOptions o = g_options;
  o.detector.type = "hog_svm";
  o.detector.hog_svm_file = detector_file;
  const HogSvmDetectorFile models = HogSvmDetectorFile::load(detector_file);
  int frames = 0, visible = 0, head_ok = 0, torso_ok = 0, both_ok = 0, false_det = 0, lit = 0, lit_ok = 0,
      off = 0, off_ok = 0, robot_free = 0, robot_free_false = 0;
  std::vector<double> ious, ms, cpu_ms, st_detect, st_motion, st_limbs;
  for (const std::string& dir : dirs) {
    const YAML::Node gt = YAML::LoadFile(dir + "/ground_truth.yaml");
    std::map<std::string, std::vector<YAML::Node>> by_viewer;
    for (const auto& f : gt["frames"]) by_viewer[f["viewer"].as<std::string>()].push_back(f);
    for (auto& [viewer, list] : by_viewer) {
      Perception p(o, std::make_unique<HogSvmSubjectDetector>(o.detector, models));
      for (std::size_t i = 0; i < list.size(); i += every) {
        const YAML::Node& f = list[i];
        const cv::Mat img = cv::imread(dir + "/" + f["image"].as<std::string>(), cv::IMREAD_COLOR);
        if (img.empty()) throw std::runtime_error(dir + ": cannot read " + f["image"].as<std::string>());
        const double c0 = threadCpuMs();
        const PerceptionResult r = p.process(img, false, f["time"].as<double>(), static_cast<std::uint32_t>(i));
        cpu_ms.push_back(threadCpuMs() - c0);
        ms.push_back(r.times.total);
        st_detect.push_back(r.times.detect);
        st_motion.push_back(r.times.motion);
        st_limbs.push_back(r.times.limbs);
        ++frames;
        const bool hv = f["head"]["visible"].as<bool>();
        const cv::Rect2d th(f["head"]["x"].as<double>(), f["head"]["y"].as<double>(), f["head"]["width"].as<double>(),
                            f["head"]["height"].as<double>());
        const cv::Rect2d tt(f["torso"]["x"].as<double>(), f["torso"]["y"].as<double>(),
                            f["torso"]["width"].as<double>(), f["torso"]["height"].as<double>());
        if (hv) {
          ++visible;
          const double hi = r.subject.found ? iou(r.subject.head, th) : 0.0;
          const double ti = r.subject.found ? iou(r.subject.torso, tt) : 0.0;
          ious.push_back(hi);
          head_ok += hi >= 0.6;
          torso_ok += ti >= 0.6;
          both_ok += hi >= 0.6 && ti >= 0.6;
          false_det += r.subject.found && hi < 0.1;
        } else {
          false_det += r.subject.found;
        }
        // Robot-free frames of the same room: the columns left and right of the robot (arms included), joined
        // and stretched back to the frame size; a fresh detector (full search) must find nothing there.
        if (hv && f["torso"]["visible"].as<bool>() && i % (10 * every) == 0) {
          const double x0 = std::min(th.x, tt.x) - 1.3 * tt.width;
          const double x1 = std::max(th.x + th.width, tt.x + tt.width) + 1.3 * tt.width;
          const int l = std::clamp(static_cast<int>(x0), 0, img.cols), r0 = std::clamp(static_cast<int>(x1), 0, img.cols);
          if (l + (img.cols - r0) >= img.cols / 3) {
            cv::Mat parts, free;
            if (l > 0 && r0 < img.cols) cv::hconcat(img.colRange(0, l), img.colRange(r0, img.cols), parts);
            else parts = l > 0 ? img.colRange(0, l) : img.colRange(r0, img.cols);
            cv::resize(parts, free, img.size());
            cv::Mat grey;
            cv::cvtColor(free, grey, cv::COLOR_BGR2GRAY);
            HogSvmSubjectDetector fresh(o.detector, models);
            ++robot_free;
            const SubjectDetection d = fresh.detect(grey);
            robot_free_false += d.found;
            if (d.found && std::getenv("GL_TRACE_DIR")) {
              cv::rectangle(free, d.head, cv::Scalar(0, 255, 255));
              cv::imwrite(std::string(std::getenv("GL_TRACE_DIR")) + "/fp" + std::to_string(robot_free) + ".png", free);
            }
          }
        }
        const LedColour truth = parseLed(f["observed_leds"].as<std::string>());
        if (truth != LedColour::Off) {
          ++lit;
          lit_ok += r.light.colour == truth;
        } else {
          ++off;
          off_ok += r.light.colour == LedColour::Off;
        }
      }
    }
  }
  auto frac = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; };
  std::printf(
      "{\"frames\": %d, \"frames_with_head\": %d, \"head_iou06_fraction\": %.4f, \"torso_iou06_fraction\": %.4f, "
      "\"both_iou06_fraction\": %.4f, \"median_head_iou\": %.4f, \"false_detection_fraction\": %.4f, "
      "\"lit_frames\": %d, \"led_correct_lit_fraction\": %.4f, \"off_frames\": %d, \"led_correct_off_fraction\": %.4f, "
      "\"ms_per_frame\": %.4f, \"detect_ms\": %.4f, \"motion_ms\": %.4f, \"limbs_ms\": %.4f, "
      "\"cpu_ms_per_frame\": %.4f, \"robot_free_frames\": %d, \"robot_free_false_fraction\": %.4f}\n",
      frames, visible, frac(head_ok, visible), frac(torso_ok, visible), frac(both_ok, visible), median(ious),
      frac(false_det, frames), lit, frac(lit_ok, lit), off, frac(off_ok, off), median(ms),
      median(st_detect), median(st_motion), median(st_limbs), median(cpu_ms), robot_free,
      frac(robot_free_false, robot_free));
  return 0;
}

// Segmentation on simulator sequences: each entry concatenates an idle render (stand_still) and a gesture render
// of the same seed and distance, seen by `viewer`; ground truth = the gesture render's start and its duration.
int segmentEval(const std::string& detector_file, const std::string& list_file) {
  PerceptionOptions o = g_options;
  o.detector.type = "hog_svm";
  o.detector.hog_svm_file = detector_file;
  const HogSvmDetectorFile models = HogSvmDetectorFile::load(detector_file);
  const YAML::Node list = YAML::LoadFile(list_file);
  int gestures = 0, found = 0, start_ok = 0, end_ok = 0, both_ok = 0, spurious = 0;
  std::vector<double> start_err, end_err;
  for (const auto& seq : list["sequences"]) {
    const std::string viewer = seq["viewer"].as<std::string>();
    const double duration = seq["duration"].as<double>();
    Perception p(o, std::make_unique<HogSvmSubjectDetector>(o.detector, models));
    double offset = 0, last = 0, gt_start = 0;
    std::uint32_t n = 0;
    std::vector<SegmentEvent> ended;
    for (const char* part : {"idle", "gesture", "tail"}) {
      if (!seq[part]) continue;
      const std::string dir = seq[part].as<std::string>();
      const YAML::Node gt = YAML::LoadFile(dir + "/ground_truth.yaml");
      if (std::string(part) == "gesture") gt_start = offset;
      for (const auto& f : gt["frames"]) {
        if (f["viewer"].as<std::string>() != viewer) continue;
        const cv::Mat img = cv::imread(dir + "/" + f["image"].as<std::string>(), cv::IMREAD_COLOR);
        if (img.empty()) throw std::runtime_error(dir + ": cannot read " + f["image"].as<std::string>());
        last = offset + f["time"].as<double>();
        const PerceptionResult r = p.process(img, false, last, n++);
        for (const auto& e : r.segments)
          if (e.phase == SegmentEvent::Phase::Ended) ended.push_back(e);
        if (std::getenv("GL_TRACE"))
          std::fprintf(stderr, "%.3f found %d head %.1f energy %.4f gesture %d\n", last, r.subject.found,
                       r.subject.head.height, r.motion_energy, r.in_gesture);
        if (std::getenv("GL_TRACE_DIR") && n % 5 == 0)
          cv::imwrite(std::string(std::getenv("GL_TRACE_DIR")) + "/t" + std::to_string(n) + ".png", drawDebug(r));
      }
      offset = last + 1.0 / 30.0;
    }
    const double gt_end = gt_start + duration;
    ++gestures;
    bool matched = false;
    for (const auto& e : ended) {
      const bool overlaps = e.end >= gt_start && e.start <= gt_end;
      if (!overlaps || matched) {
        ++spurious;
        continue;
      }
      matched = true;
      ++found;
      start_err.push_back(std::abs(e.start - gt_start));
      end_err.push_back(std::abs(e.end - gt_end));
      start_ok += std::abs(e.start - gt_start) <= 0.3;
      end_ok += std::abs(e.end - gt_end) <= 0.3;
      both_ok += std::abs(e.start - gt_start) <= 0.3 && std::abs(e.end - gt_end) <= 0.3;
    }
    std::fprintf(stderr, "  %s: truth %.2f-%.2f s, found %zu segment(s)%s\n", seq["gesture"].as<std::string>().c_str(),
                 gt_start, gt_end, ended.size(),
                 ended.empty() ? "" : (" first " + std::to_string(ended[0].start) + "-" + std::to_string(ended[0].end)).c_str());
  }
  auto frac = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; };
  std::printf(
      "{\"gestures\": %d, \"found_fraction\": %.4f, \"start_within_03_fraction\": %.4f, "
      "\"end_within_03_fraction\": %.4f, \"both_within_03_fraction\": %.4f, \"median_start_error_s\": %.4f, "
      "\"median_end_error_s\": %.4f, \"spurious_segments\": %d}\n",
      gestures, frac(found, gestures), frac(start_ok, gestures), frac(end_ok, gestures), frac(both_ok, gestures),
      median(start_err), median(end_err), spurious);
  return 0;
}

const char* kUsage =
    "usage: perception_bench --speed [--frames 300] [--threads 0]\n"
    "       perception_bench --eval --detector-file F [--every 1] DIR...\n"
    "       perception_bench --segments LIST.yaml --detector-file F\n"
    "       [--config perception.yaml] with any of them\n";

}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  bool do_speed = false, do_eval = false;
  std::string segment_list;
  int frames = 300, threads = 0, every = 1;
  std::string detector_file;
  std::vector<std::string> dirs;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
        return argv[++i];
      };
      if (a == "--speed") do_speed = true;
      else if (a == "--eval") do_eval = true;
      else if (a == "--segments") segment_list = next();
      else if (a == "--frames") frames = std::stoi(next());
      else if (a == "--threads") threads = std::stoi(next());
      else if (a == "--every") every = std::max(1, std::stoi(next()));
      else if (a == "--detector-file") detector_file = next();
      else if (a == "--config") g_options = loadOptionsFile(next());
      else if (a.rfind("--", 0) == 0) throw std::runtime_error("unknown argument " + a);
      else dirs.push_back(a);
    }
    cv::setNumThreads(threads);
    if (do_speed) return speed(std::max(60, frames));
    if (!segment_list.empty()) {
      if (detector_file.empty()) throw std::runtime_error("--segments needs --detector-file");
      return segmentEval(detector_file, segment_list);
    }
    if (do_eval) {
      if (detector_file.empty() || dirs.empty()) throw std::runtime_error("--eval needs --detector-file and DIRs");
      return eval(detector_file, dirs, every);
    }
    throw std::runtime_error("give --speed or --eval");
  } catch (const std::exception& e) {
    std::cerr << "perception_bench: " << e.what() << "\n";
    return 1;
  }
}
