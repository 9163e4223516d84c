// extract_dataset: recorded gestures -> dataset folder (affinity matrices, labels.csv, sequences/, affinity.yaml).
//
//   rosrun gesture_learning extract_dataset --bag B [--bag B2 ...] --out DIR [--segmentation motion|oracle]
//       [--camera /learner/camera/image_raw] [--performer demonstrator] [--events /primitive_events]
//       [--perception-config config/perception.yaml] [--detector models/nao_detector.yaml] [--detector-type hog_svm]
//       [--recognition-config config/recognition.yaml] [--frames-csv FILE] [--from SECONDS]
//   rosrun gesture_learning extract_dataset --video FILE --segments CSV --out DIR [--fps N] [same options]
//       (CSV: header `start,end,label`, seconds from the first frame; the ground truth of the video)
//   rosrun gesture_learning extract_dataset --bag B --segments CSV --out DIR [same options]
//       (a bag of a real camera, without PrimitiveEvents: CSV times are the bag's image stamps, seconds)
//
// Every image goes through vision::Perception::process(), the very code the Perception nodelet runs, with the
// options loaded the way the nodelet gets them (config/perception.yaml, then detector/hog_svm_file and
// detector/type as perception.launch sets them). Segments come from its motion segmentation, or (oracle) from the
// ground truth fed through Perception::addPrimitiveEvent. Each segment is labelled by the performer's ground-truth
// execution it overlaps most; the frames are cut with recognition::cutSegments (the rule the Recognition nodelet
// applies live) and written with recognition::writeAffinityDataset. Alongside: extraction.csv (one row per
// execution and per spurious segment) and extraction.yaml (the segmentation statistics).
// Deterministic: OpenCV runs single-threaded here, so the same bag gives byte-identical files.
#include "gesture_learning/PrimitiveEvent.h"
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/segment_buffer.h"
#include "gesture_learning/recognition/sequences.h"
#include "gesture_learning/ros/msg_conversion.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/ros/tool_perception.h"
#include "gesture_learning/vision/perception.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace rec = gesture_learning::recognition;
namespace vis = gesture_learning::vision;
namespace common = gesture_learning::common;
using gesture_learning::ImageView;
using gesture_learning::common::FeatureGraphSequence;
using gesture_learning::packagePath;
using gesture_learning::viewImage;

namespace {

struct Args {
  std::vector<std::string> bags;
  std::string video, segments_csv, out, camera = "/learner/camera/image_raw";
  std::string performer = "demonstrator", events = "/primitive_events";
  gesture_learning::ToolPerceptionArgs perception;  // the flags and defaults perception_video shares
  std::string recognition_config;
  std::string frames_csv;  // optional per-frame log (motion energy, segmentation state): why a gesture was missed
  double fps = 0;
  // Bag images stamped earlier are skipped. The recorder subscribes at a time that varies from run to run, and
  // perception's background model starts from the first image it gets: a fixed first image makes two recordings
  // of the same timeline give the same dataset. 0 = from the first image.
  double from = 0;
  bool quiet = false;
};

// One ground-truth execution of the performer (a PrimitiveEvent STARTED/ENDED pair, or a CSV row).
struct Execution {
  std::uint32_t id = 0;
  std::string label;
  double start = 0, end = 0;
  bool ended = false;
};

struct Source {  // one recording (bag or video) after perception
  std::string name;
  FeatureGraphSequence stream;
  std::vector<vis::SegmentEvent> segments;  // the ENDED segment events perception gave
  std::vector<Execution> executions;
  std::size_t images = 0, rejected = 0, subject_found = 0;
  std::size_t gaps = 0;  // image seq numbers skipped: frames the recorder dropped
  double first_stamp = 0, last_stamp = 0;
  std::ostringstream frames;  // --frames-csv rows
};

const char* kUsage =
    "usage: extract_dataset (--bag B [--bag B2 ...] | --bag B --segments CSV | --video FILE --segments CSV [--fps N])\n"
    "         --out DIR\n"
    "         [--segmentation motion|oracle] [--camera TOPIC] [--performer ROBOT] [--events TOPIC]\n"
    "         [--perception-config F] [--detector F] [--detector-type hog_svm|haar] [--recognition-config F]\n"
    "         [--frames-csv F (per frame: subject found, head px, motion energy, in gesture)]\n"
    "         [--from S (bag images stamped before S seconds are skipped)] [--quiet]\n";

Args parseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "-h" || k == "--help") {
      std::printf("%s", kUsage);
      std::exit(0);
    }
    if (k == "--quiet") {
      a.quiet = true;
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(k + " needs a value");
    const std::string v = argv[++i];
    if (k == "--bag") a.bags.push_back(v);
    else if (k == "--video") a.video = v;
    else if (k == "--segments") a.segments_csv = v;
    else if (k == "--fps") a.fps = std::stod(v);
    else if (k == "--out") a.out = v;
    else if (gesture_learning::parseToolPerceptionFlag(k, v, a.perception)) continue;
    else if (k == "--camera") a.camera = v;
    else if (k == "--performer") a.performer = v;
    else if (k == "--events") a.events = v;
    else if (k == "--recognition-config") a.recognition_config = v;
    else if (k == "--frames-csv") a.frames_csv = v;
    else if (k == "--from") a.from = std::stod(v);
    else throw std::invalid_argument("unknown argument " + k);
  }
  if (a.out.empty()) throw std::invalid_argument("--out DIR is required");
  if (a.bags.empty() == a.video.empty()) throw std::invalid_argument("give either --bag (one or more) or --video");
  if (a.from < 0) throw std::invalid_argument("--from must be >= 0 seconds");
  if (a.from > 0 && !a.video.empty()) throw std::invalid_argument("--from applies to --bag only");
  if (!a.video.empty() && a.segments_csv.empty())
    throw std::invalid_argument("--video needs --segments CSV (start,end,label: the ground truth)");
  if (!a.segments_csv.empty() && a.bags.size() > 1)
    throw std::invalid_argument("--segments CSV labels one recording: give one --bag with it");
  if (a.recognition_config.empty()) a.recognition_config = packagePath("config/recognition.yaml");
  return a;
}

// The options as the Perception nodelet gets them from perception.launch (ros/tool_perception.h), with the
// performer as the oracle segmenter's robot.
vis::PerceptionOptions perceptionOptions(const Args& a, const std::string& oracle_robot) {
  gesture_learning::ToolPerceptionArgs p = a.perception;
  p.oracle_robot = oracle_robot;
  return gesture_learning::toolPerceptionOptions(p, "extract_dataset");
}

class Progress {
 public:
  Progress(bool quiet, std::string name, std::size_t total)
      : quiet_(quiet), name_(std::move(name)), total_(total), t0_(std::chrono::steady_clock::now()) {}
  void tick(std::size_t done, double sim_s, std::size_t segments) {
    const double wall = seconds();
    if (quiet_ || (done != total_ && wall - last_ < 5.0)) return;
    last_ = wall;
    std::fprintf(stderr, "extract_dataset: %s: %zu/%zu images (%.1f s recorded, %zu segments) %.0f s, %.1f images/s\n",
                 name_.c_str(), done, total_, sim_s, segments, wall, done / std::max(wall, 1e-9));
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  bool quiet_;
  std::string name_;
  std::size_t total_;
  std::chrono::steady_clock::time_point t0_;
  double last_ = 0;
};

// Runs the perception core on one frame and collects its outputs into `src`.
void perceive(vis::Perception& perception, const cv::Mat& image, bool rgb, double stamp, std::uint32_t seq,
              Source& src, std::string& first_error) {
  const vis::PerceptionResult r = perception.process(image, rgb, stamp, seq);
  if (src.images == 0) src.first_stamp = stamp;
  ++src.images;
  src.last_stamp = stamp;
  if (!r.ok) {
    ++src.rejected;
    if (first_error.empty()) first_error = "frame " + std::to_string(seq) + ": " + r.error;
    return;
  }
  src.subject_found += r.subject.found;
  char row[160];
  std::snprintf(row, sizeof row, "%s,%u,%.4f,%d,%.2f,%.5f,%d\n", src.name.c_str(), seq, stamp, r.subject.found ? 1 : 0,
                r.subject.found ? r.subject.head.height : 0.0, r.motion_energy, r.in_gesture ? 1 : 0);
  src.frames << row;
  src.stream.push_back(r.graph);
  for (const auto& e : r.segments)
    if (e.phase == vis::SegmentEvent::Phase::Ended) src.segments.push_back(e);
}

std::vector<Execution> finishedExecutions(const std::map<std::uint32_t, Execution>& by_id, const std::string& where) {
  std::vector<Execution> out;
  for (const auto& [id, e] : by_id) {
    if (!e.ended) {
      std::fprintf(stderr, "extract_dataset: %s: execution %u (%s) has no ENDED event; ignored\n", where.c_str(), id,
                   e.label.c_str());
      continue;
    }
    out.push_back(e);
  }
  std::sort(out.begin(), out.end(), [](const Execution& a, const Execution& b) { return a.start < b.start; });
  return out;
}

std::vector<Execution> readSegmentsCsv(const std::string& path);

Source readBag(const std::string& path, const Args& a) {
  if (!fs::exists(path)) throw std::runtime_error(path + ": no such bag");
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": cannot open bag: " + e.what());
  }
  Source src;
  src.name = fs::path(path).filename().string();
  // Which topics the bag has: a wrong --camera is named with the image topics that do exist.
  std::string image_topics;
  bool has_camera = false, has_events = false;
  {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      if (c->topic == a.camera) {
        if (c->datatype != "sensor_msgs/Image")
          throw std::runtime_error(path + ": topic " + a.camera + " is " + c->datatype + ", not sensor_msgs/Image");
        has_camera = true;
      }
      if (c->topic == a.events) has_events = true;
      if (c->datatype == "sensor_msgs/Image" && image_topics.find(c->topic) == std::string::npos)
        image_topics += " " + c->topic;
    }
  }
  if (!has_camera)
    throw std::runtime_error(path + ": no topic " + a.camera + " (image topics in the bag:" +
                             (image_topics.empty() ? std::string(" none") : image_topics) + "); use --camera");
  // A bag of a real camera has no PrimitiveEvents: its ground truth comes from --segments, in the bag's image
  // time, as for a video.
  const bool labels_from_csv = !a.segments_csv.empty();
  if (!has_events && !labels_from_csv)
    throw std::runtime_error(path + ": no topic " + a.events +
                             " (the ground truth PrimitiveEvents); use --events, or --segments CSV for a bag without them");

  // Ground truth first (a cheap pass): the labels, and in oracle mode the segmentation input, fed before any image
  // so the result does not depend on how events and images interleaved in the recording.
  std::map<std::uint32_t, Execution> by_id;
  std::vector<gesture_learning::PrimitiveEvent> events;
  if (labels_from_csv) {
    src.executions = readSegmentsCsv(a.segments_csv);
    for (const auto& x : src.executions) {  // the oracle segmenter's input, as PrimitiveEvents would give it
      gesture_learning::PrimitiveEvent e;
      e.robot = a.performer;
      e.primitive = x.label;
      e.execution_id = x.id;
      for (const bool started : {true, false}) {
        e.phase = started ? gesture_learning::PrimitiveEvent::STARTED : gesture_learning::PrimitiveEvent::ENDED;
        e.header.stamp = ros::Time(started ? x.start : x.end);
        events.push_back(e);
      }
    }
  } else {
    rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{a.events}));
    for (const rosbag::MessageInstance& m : view) {
      auto e = m.instantiate<gesture_learning::PrimitiveEvent>();
      if (!e) throw std::runtime_error(path + ": " + a.events + " does not hold gesture_learning/PrimitiveEvent");
      events.push_back(*e);
      if (e->robot != a.performer) continue;
      Execution& x = by_id[e->execution_id];
      x.id = e->execution_id;
      x.label = e->primitive;
      if (e->phase == gesture_learning::PrimitiveEvent::STARTED) x.start = e->header.stamp.toSec();
      else {
        x.end = e->header.stamp.toSec();
        x.ended = true;
      }
    }
  }
  if (!labels_from_csv) src.executions = finishedExecutions(by_id, path);
  if (src.executions.empty())
    throw std::runtime_error(path + ": no complete execution of robot '" + a.performer + "' on " + a.events +
                             " (wrong --performer?)");

  vis::Perception perception(perceptionOptions(a, a.performer));
  if (a.perception.segmentation == "oracle") {
    std::stable_sort(events.begin(), events.end(), [](const auto& x, const auto& y) {
      return x.header.stamp < y.header.stamp;
    });
    for (const auto& e : events)
      perception.addPrimitiveEvent(e.robot, e.primitive, e.phase == gesture_learning::PrimitiveEvent::STARTED,
                                   e.header.stamp.toSec());
  }

  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{a.camera}));
  Progress progress(a.quiet, src.name, view.size());
  std::string first_error;
  double last = -1;
  std::uint32_t last_seq = 0;
  for (const rosbag::MessageInstance& m : view) {
    auto image = m.instantiate<sensor_msgs::Image>();
    if (!image) continue;
    const double stamp = image->header.stamp.toSec();
    if (stamp < a.from) continue;
    if (stamp < last) {
      std::fprintf(stderr, "extract_dataset: %s: image %u goes back in time (%.3f < %.3f); skipped\n", path.c_str(),
                   image->header.seq, stamp, last);
      continue;
    }
    last = stamp;
    if (src.images > 0 && image->header.seq > last_seq + 1) src.gaps += image->header.seq - last_seq - 1;
    last_seq = image->header.seq;
    ImageView view;  // as the Perception nodelet views images
    try {
      view = viewImage(image);
    } catch (const cv_bridge::Exception& ex) {
      throw std::runtime_error(path + ": image " + std::to_string(image->header.seq) + " on " + a.camera +
                               " (encoding '" + image->encoding + "'): " + ex.what());
    }
    perceive(perception, view.image->image, view.rgb, stamp, image->header.seq, src, first_error);
    progress.tick(src.images, src.last_stamp - src.first_stamp, src.segments.size());
  }
  if (src.images == 0) throw std::runtime_error(path + ": no images on " + a.camera);
  if (src.stream.empty()) throw std::runtime_error(path + ": every image was rejected by perception (" + first_error + ")");
  if (src.gaps)
    std::fprintf(stderr, "extract_dataset: %s: %zu images missing from the recording (gaps in header.seq): the "
                 "recorder fell behind\n", path.c_str(), src.gaps);
  if (src.rejected)
    std::fprintf(stderr, "extract_dataset: %s: %zu of %zu images rejected, first: %s\n", path.c_str(), src.rejected,
                 src.images, first_error.c_str());
  return src;
}

std::vector<Execution> readSegmentsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read segments CSV");
  std::string line;
  if (!std::getline(in, line) || line.rfind("start,end,label", 0) != 0)
    throw std::runtime_error(path + ": first line must be the header start,end,label");
  std::vector<Execution> out;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string s, e, label;
    std::getline(ss, s, ',');
    std::getline(ss, e, ',');
    std::getline(ss, label, ',');
    Execution x;
    try {
      x.start = std::stod(s);
      x.end = std::stod(e);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": row " + std::to_string(row) + ": start and end must be numbers");
    }
    if (!(x.end > x.start) || label.empty())
      throw std::runtime_error(path + ": row " + std::to_string(row) + ": needs start < end and a label");
    x.id = static_cast<std::uint32_t>(out.size() + 1);
    x.label = label;
    x.ended = true;
    out.push_back(x);
  }
  if (out.empty()) throw std::runtime_error(path + ": no segments");
  return out;
}

Source readVideo(const Args& a) {
  if (!fs::exists(a.video)) throw std::runtime_error(a.video + ": no such video");
  Source src;
  src.name = fs::path(a.video).filename().string();
  src.executions = readSegmentsCsv(a.segments_csv);
  const std::string robot = "video";
  vis::Perception perception(perceptionOptions(a, robot));
  if (a.perception.segmentation == "oracle")
    for (const auto& x : src.executions) {
      perception.addPrimitiveEvent(robot, x.label, true, x.start);
      perception.addPrimitiveEvent(robot, x.label, false, x.end);
    }
  cv::VideoCapture cap(a.video);
  if (!cap.isOpened()) throw std::runtime_error(a.video + ": cannot open video");
  double fps = a.fps > 0 ? a.fps : cap.get(cv::CAP_PROP_FPS);
  if (!(fps > 0)) throw std::runtime_error(a.video + ": unknown frame rate; pass --fps");
  const auto total = static_cast<std::size_t>(std::max(0.0, cap.get(cv::CAP_PROP_FRAME_COUNT)));
  Progress progress(a.quiet, src.name, total);
  std::string first_error;
  cv::Mat frame;
  std::uint32_t seq = 0;
  while (cap.read(frame)) {
    perceive(perception, frame, false, seq / fps, seq, src, first_error);
    ++seq;
    progress.tick(src.images, src.last_stamp, src.segments.size());
  }
  if (src.images == 0) throw std::runtime_error(a.video + ": no frames");
  if (src.stream.empty()) throw std::runtime_error(a.video + ": every frame was rejected (" + first_error + ")");
  return src;
}

double overlap(double a0, double a1, double b0, double b1) { return std::max(0.0, std::min(a1, b1) - std::max(a0, b0)); }

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct LabelStats {
  int executions = 0, found = 0;
};

struct Stats {
  int executions = 0, found = 0, missed = 0, spurious = 0, fragments = 0, segments = 0, too_short = 0;
  std::vector<double> start_errors, end_errors;  // segment - ground truth, seconds
  std::map<std::string, LabelStats> per_label;
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

double absMedian(std::vector<double> v) {
  for (auto& x : v) x = std::fabs(x);
  return median(v);
}

// Matches one source's segments to its ground-truth executions and returns the spans to cut. Each segment goes to
// the execution it overlaps most (none: spurious); an execution's sample is its segment of largest overlap, and
// further segments on it are fragments. Counts go to `st`, one row per execution and spurious segment to `csv`;
// `counters` numbers the stems per label across sources.
std::vector<rec::SegmentSpan> matchSegments(const Source& src, int min_frames, std::map<std::string, int>& counters,
                                            Stats& st, std::ostream& csv) {
  std::vector<int> owner(src.segments.size(), -1);
  std::vector<double> best(src.segments.size(), 0.0);
  for (std::size_t s = 0; s < src.segments.size(); ++s)
    for (std::size_t x = 0; x < src.executions.size(); ++x) {
      const double o =
          overlap(src.segments[s].start, src.segments[s].end, src.executions[x].start, src.executions[x].end);
      if (o > best[s]) {
        best[s] = o;
        owner[s] = static_cast<int>(x);
      }
    }
  st.segments += static_cast<int>(src.segments.size());
  std::vector<rec::SegmentSpan> spans;
  for (std::size_t x = 0; x < src.executions.size(); ++x) {
    const Execution& ex = src.executions[x];
    int chosen = -1, assigned = 0;
    for (std::size_t s = 0; s < src.segments.size(); ++s)
      if (owner[s] == static_cast<int>(x)) {
        ++assigned;
        if (chosen < 0 || best[s] > best[chosen]) chosen = static_cast<int>(s);
      }
    ++st.executions;
    ++st.per_label[ex.label].executions;
    csv << src.name << "," << ex.id << "," << ex.label << "," << fmt(ex.start) << "," << fmt(ex.end) << ",";
    if (chosen < 0) {
      ++st.missed;
      csv << "missed,,,,,,\n";
      continue;
    }
    st.fragments += assigned - 1;
    const vis::SegmentEvent& seg = src.segments[chosen];
    const FeatureGraphSequence frames = rec::selectSegment(src.stream, seg.start, seg.end);
    if (static_cast<int>(frames.size()) < min_frames) {
      ++st.too_short;
      csv << "too_short," << fmt(seg.start) << "," << fmt(seg.end) << "," << frames.size() << ",,,\n";
      continue;
    }
    ++st.found;
    ++st.per_label[ex.label].found;
    st.start_errors.push_back(seg.start - ex.start);
    st.end_errors.push_back(seg.end - ex.end);
    char stem[128];
    std::snprintf(stem, sizeof stem, "%s_%03d", ex.label.c_str(), counters[ex.label]++);
    spans.push_back({seg.start, seg.end, stem, ex.label, ""});
    csv << (assigned > 1 ? "found_split" : "found") << "," << fmt(seg.start) << "," << fmt(seg.end) << ","
        << frames.size() << "," << fmt(seg.start - ex.start) << "," << fmt(seg.end - ex.end) << "," << stem << "\n";
  }
  for (std::size_t s = 0; s < src.segments.size(); ++s)
    if (owner[s] < 0) {
      ++st.spurious;
      csv << src.name << ",,,,,spurious," << fmt(src.segments[s].start) << "," << fmt(src.segments[s].end) << ","
          << src.segments[s].frames << ",,,\n";
    }
  return spans;
}

// Writes `path` through `write` (streamed: the frames CSV of a long bag is large); `what` names the option.
void writeText(const fs::path& path, const std::function<void(std::ostream&)>& write, const std::string& what) {
  std::ofstream f(path);
  write(f);
  if (!f) throw std::runtime_error(path.string() + ": cannot write" + what);
}

// extraction.yaml: what went in, what perception saw and how segmentation matched the ground truth.
void writeReport(const Args& a, const std::vector<Source>& sources, const Stats& st) {
  cv::FileStorage y((fs::path(a.out) / "extraction.yaml").string(),
                    cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!y.isOpened()) throw std::runtime_error(a.out + "/extraction.yaml: cannot write");
  y << "format" << "gesture_learning/extraction_report" << "version" << 1;
  y << "inputs" << "[";
  for (const auto& s : sources) y << s.name;
  y << "]";
  y << "segmentation" << a.perception.segmentation << "camera" << (a.video.empty() ? a.camera : a.video) << "performer"
    << a.performer;
  std::size_t images = 0, found = 0, gaps = 0, rejected = 0;
  for (const auto& s : sources) {
    images += s.images;
    found += s.subject_found;
    gaps += s.gaps;
    rejected += s.rejected;
  }
  y << "images" << static_cast<int>(images) << "images_missing" << static_cast<int>(gaps) << "images_rejected"
    << static_cast<int>(rejected) << "subject_found" << static_cast<int>(found);
  y << "executions" << st.executions << "segments" << st.segments << "sequences" << st.found << "missed" << st.missed
    << "spurious" << st.spurious << "fragments" << st.fragments << "too_short" << st.too_short;
  y << "start_error_median_s" << median(st.start_errors) << "end_error_median_s" << median(st.end_errors);
  y << "start_error_abs_median_s" << absMedian(st.start_errors) << "end_error_abs_median_s"
    << absMedian(st.end_errors);
  y << "per_label" << "{";
  for (const auto& [label, ls] : st.per_label)
    y << label << "{" << "executions" << ls.executions << "sequences" << ls.found << "}";
  y << "}";
}

void printSummary(const Args& a, const Stats& st, double wall) {
  std::printf("extract_dataset: %s: %d sequences from %d executions (%d missed, %d too short), %d segments "
              "(%d spurious, %d extra fragments); start error median %+.3f s (|.| %.3f), end error median %+.3f s "
              "(|.| %.3f); %.1f s\n",
              a.out.c_str(), st.found, st.executions, st.missed, st.too_short, st.segments, st.spurious, st.fragments,
              median(st.start_errors), absMedian(st.start_errors), median(st.end_errors), absMedian(st.end_errors),
              wall);
  for (const auto& [label, ls] : st.per_label)
    std::printf("extract_dataset:   %-12s %d / %d executions segmented\n", label.c_str(), ls.found, ls.executions);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parseArgs(argc, argv);
    cv::setNumThreads(1);  // parallel loops may merge detections in varying order: one thread is reproducible
    const rec::RecognitionConfig rc = rec::loadRecognitionConfig(a.recognition_config);
    const auto t0 = std::chrono::steady_clock::now();

    std::vector<Source> sources;
    if (!a.video.empty()) sources.push_back(readVideo(a));
    for (const auto& b : a.bags) sources.push_back(readBag(b, a));

    std::vector<rec::LabelledSequence> items;
    std::map<std::string, int> counters;
    Stats st;
    std::ostringstream csv;
    csv << "source,execution,label,gt_start,gt_end,status,seg_start,seg_end,frames,start_error,end_error,stem\n";
    for (const Source& src : sources)
      for (auto& it : rec::cutSegments(src.stream, matchSegments(src, rc.min_frames, counters, st, csv)))
        items.push_back(std::move(it));
    if (items.empty())
      throw std::runtime_error("no gesture was segmented in any input (" + std::to_string(st.executions) +
                               " executions, " + std::to_string(st.segments) + " segments): nothing to write");

    rec::writeAffinityDataset(a.out, items, rc.affinity);
    if (!a.frames_csv.empty()) {
      writeText(a.frames_csv, [&](std::ostream& f) {
        f << "source,seq,stamp,subject_found,head_px,motion_energy,in_gesture\n";
        for (const auto& src : sources) f << src.frames.str();
      }, " (--frames-csv)");
    }
    writeText(fs::path(a.out) / "extraction.csv", [&](std::ostream& f) { f << csv.str(); }, "");
    writeReport(a, sources, st);
    printSummary(a, st, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "extract_dataset: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "extract_dataset: %s\n", e.what());
    return 1;
  }
}
