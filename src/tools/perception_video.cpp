// perception_video: runs the perception core (the same code as the Perception nodelet) over a video file.
//
//   perception_video --video FILE [--perception-config F] [--detector F] [--detector-type hog_svm|haar]
//       [--out result.yaml] [--debug-video out.avi] [--debug-dir DIR] [--fps 30]
// The perception flags and their defaults are extract_dataset's (ros/tool_perception.h): the shipped config and NAO
// detector, as perception.launch loads them.
// Writes per-frame feature graphs, LED readings and the gesture segments as YAML; exits non-zero on error.
#include "gesture_learning/common/cli.h"
#include "gesture_learning/ros/tool_perception.h"
#include "gesture_learning/vision/perception.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>
#include <iostream>
#include <string>

using namespace gesture_learning::vision;

namespace {
const std::string usage() {
  return std::string("usage: perception_video --video FILE [--out F.yaml] [--debug-video F.avi] [--debug-dir DIR] "
                     "[--fps N]\n") + gesture_learning::kToolPerceptionUsage;
}
}  // namespace

int main(int argc, char** argv) {
  std::string video, out, debug_video, debug_dir;
  gesture_learning::ToolPerceptionArgs perception_args;
  double fps_override = 0;
  const std::string kUsage = usage();
  if (gesture_learning::common::printHelp(argc, argv, kUsage.c_str())) return 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "perception_video: " << a << " needs a value\n";
      return 2;
    }
    const std::string v = argv[++i];
    try {
      if (gesture_learning::parseToolPerceptionFlag(a, v, perception_args)) continue;
    } catch (const std::invalid_argument& e) {
      std::cerr << "perception_video: " << e.what() << "\n";
      return 2;
    }
    if (a == "--video") video = v;
    else if (a == "--out") out = v;
    else if (a == "--debug-video") debug_video = v;
    else if (a == "--debug-dir") debug_dir = v;
    else if (a == "--fps") fps_override = std::stod(v);
    else {
      std::cerr << "perception_video: unknown argument " << a << "\n";
      return 2;
    }
  }
  if (video.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  if (perception_args.segmentation == "oracle") {
    std::cerr << "perception_video: --segmentation oracle needs the performer's PrimitiveEvents, which a video has "
                 "not; use extract_dataset --bag\n";
    return 2;
  }
  try {
    Perception perception(gesture_learning::toolPerceptionOptions(perception_args, "perception_video"));
    cv::VideoCapture cap(video);
    if (!cap.isOpened()) throw std::runtime_error(video + ": cannot open video");
    double fps = fps_override > 0 ? fps_override : cap.get(cv::CAP_PROP_FPS);
    if (!(fps > 0)) fps = 30;
    cv::FileStorage fs;
    if (!out.empty()) {
      fs.open(out, cv::FileStorage::WRITE);
      if (!fs.isOpened()) throw std::runtime_error(out + ": cannot write");
      fs << "video" << video << "fps" << fps << "frames" << "[";
    }
    cv::VideoWriter writer;
    std::vector<SegmentEvent> segments;
    cv::Mat frame;
    std::uint32_t seq = 0;
    int found = 0;
    while (cap.read(frame)) {
      const double stamp = seq / fps;
      const PerceptionResult r = perception.process(frame, false, stamp, seq);
      if (!r.ok) throw std::runtime_error(video + ": frame " + std::to_string(seq) + ": " + r.error);
      found += r.subject.found;
      for (const auto& e : r.segments) segments.push_back(e);
      if (fs.isOpened()) {
        fs << "{" << "seq" << static_cast<int>(seq) << "stamp" << stamp << "subject_found" << r.subject.found
           << "motion_energy" << r.motion_energy << "in_gesture" << r.in_gesture << "led"
           << static_cast<int>(r.light.colour) << "led_confidence" << r.light.confidence << "vertices" << "[";
        for (const auto& v : r.graph.vertices)
          fs << "[:" << static_cast<int>(v.kind) << v.x << v.y << v.confidence << v.parent << "]";
        fs << "]" << "}";
      }
      if (!debug_video.empty() || !debug_dir.empty()) {
        const cv::Mat dbg = drawDebug(r);
        if (!debug_video.empty()) {
          if (!writer.isOpened() && !writer.open(debug_video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                                                 dbg.size()))
            throw std::runtime_error(debug_video + ": cannot write video");
          writer << dbg;
        }
        if (!debug_dir.empty()) {
          char name[32];
          std::snprintf(name, sizeof name, "/debug_%05u.png", seq);
          cv::imwrite(debug_dir + name, dbg);
        }
      }
      ++seq;
    }
    if (fs.isOpened()) {
      fs << "]" << "segments" << "[";
      for (const auto& e : segments)
        if (e.phase == SegmentEvent::Phase::Ended)
          fs << "{" << "id" << static_cast<int>(e.id) << "start" << e.start << "end" << e.end << "frames"
             << static_cast<int>(e.frames) << "}";
      fs << "]";
    }
    int ended = 0;
    for (const auto& e : segments) ended += e.phase == SegmentEvent::Phase::Ended;
    std::cout << "perception_video: " << seq << " frames, subject found in " << found << ", " << ended
              << " gesture segments" << (out.empty() ? "" : " -> " + out) << "\n";
    if (seq == 0) throw std::runtime_error(video + ": no frames");
  } catch (const std::exception& e) {
    std::cerr << "perception_video: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
