#include "gesture_learning/vision/perception.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace gesture_learning::vision {
namespace {

using common::FeatureEdge;
using common::FeatureVertex;
using common::VertexKind;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

cv::Point2d centre(const cv::Rect2d& r) { return {r.x + r.width / 2, r.y + r.height / 2}; }
double dist(const cv::Point2d& a, const cv::Point2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

// --- feature graph -------------------------------------------------------------------------------------------------
void FeatureGraphBuilder::setReference(const SubjectDetection& s) {
  if (!s.found) return;
  origin_ = centre(s.torso);
  unit_ = std::max(1.0, s.head.height);
  has_reference_ = true;
}

common::FeatureGraph FeatureGraphBuilder::build(const SubjectDetection& s, Limbs& limbs, double stamp,
                                                std::uint32_t seq, double motion_energy) {
  common::FeatureGraph g;
  g.stamp = stamp;
  g.image_seq = seq;
  g.motion_energy = static_cast<float>(motion_energy);
  g.subject_found = s.found;
  if (!s.found) return g;
  // Stable hand identity: a hand that crossed to the other side keeps its name when swapping explains the
  // positions much better than keeping the sides.
  if (limbs[0].found && limbs[1].found && last_found_[0] && last_found_[1]) {
    const double keep = dist(limbs[0].hand, last_hands_[0]) + dist(limbs[1].hand, last_hands_[1]);
    const double swap = dist(limbs[0].hand, last_hands_[1]) + dist(limbs[1].hand, last_hands_[0]);
    if (swap < 0.5 * keep && keep > s.head.height) {
      std::swap(limbs[0].hand, limbs[1].hand);
      std::swap(limbs[0].elbow, limbs[1].elbow);
      std::swap(limbs[0].details, limbs[1].details);
    }
  }
  for (int i = 0; i < 2; ++i) {
    last_found_[i] = limbs[i].found;
    if (limbs[i].found) last_hands_[i] = limbs[i].hand;
  }
  const cv::Point2d origin = has_reference_ ? origin_ : centre(s.torso);
  const double unit = has_reference_ ? unit_ : std::max(1.0, s.head.height);
  g.head_size_px = static_cast<float>(unit);
  auto add = [&](VertexKind kind, const cv::Point2d& p, double confidence, int parent = -1) {
    FeatureVertex v;
    v.kind = kind;
    v.x = static_cast<float>((p.x - origin.x) / unit);
    v.y = static_cast<float>(-(p.y - origin.y) / unit);  // y up
    v.confidence = static_cast<float>(std::clamp(confidence, 0.0, 1.0));
    v.parent = parent;
    g.vertices.push_back(v);
    return static_cast<int>(g.vertices.size()) - 1;
  };
  auto edge = [&](int a, int b) {
    if (a < 0 || b < 0) return;
    const auto& va = g.vertices[a];
    const auto& vb = g.vertices[b];
    const double dx = vb.x - va.x, dy = vb.y - va.y;
    g.edges.push_back({a, b, static_cast<float>(std::hypot(dx, dy)), static_cast<float>(std::atan2(dy, dx))});
  };
  const int head = add(VertexKind::Head, centre(s.head), s.head_confidence);
  const int torso = add(VertexKind::Torso, centre(s.torso), s.torso_confidence);
  edge(torso, head);
  const VertexKind shoulder_kind[2] = {VertexKind::LeftShoulder, VertexKind::RightShoulder};
  const VertexKind elbow_kind[2] = {VertexKind::LeftElbow, VertexKind::RightElbow};
  const VertexKind hand_kind[2] = {VertexKind::LeftHand, VertexKind::RightHand};
  int hands[2] = {-1, -1};
  for (int i = 0; i < 2; ++i) {
    const Limb& l = limbs[i];
    // Shoulders belong to the torso: present whenever the subject is, so graphs of one gesture keep their shape.
    const int sh = add(shoulder_kind[i], l.shoulder, 0.8 * s.torso_confidence);
    edge(torso, sh);
    if (!l.found) continue;
    const int el = add(elbow_kind[i], l.elbow, l.elbow_confidence * l.hand_confidence);
    edge(sh, el);
    hands[i] = add(hand_kind[i], l.hand, l.hand_confidence);
    edge(el, hands[i]);
    edge(head, hands[i]);  // the thesis' face-hand edges
    for (const auto& d : l.details) edge(hands[i], add(VertexKind::Detail, d, 0.5 * l.hand_confidence, hands[i]));
  }
  edge(hands[0], hands[1]);
  if (has_reference_) {
    const cv::Point2d c = centre(s.torso);
    g.displacement_x = static_cast<float>((c.x - origin_.x) / unit_);
    g.displacement_y = static_cast<float>(-(c.y - origin_.y) / unit_);
  }
  return g;
}

// --- pipeline ------------------------------------------------------------------------------------------------------
cv::Rect motionRegion(const SubjectDetection& s, const cv::Size& size) {
  const cv::Rect all(0, 0, size.width, size.height);
  if (!s.found) return all;
  const double h = s.head.height;
  const cv::Rect2d r(s.torso.x - 2.5 * h, s.head.y - 1.5 * h, s.torso.width + 5 * h,
                     s.torso.y + s.torso.height + 0.5 * h - (s.head.y - 1.5 * h));
  return cv::Rect(static_cast<int>(r.x), static_cast<int>(r.y), static_cast<int>(r.width),
                  static_cast<int>(r.height)) & all;
}

// Head and torso grown by `margin` head heights, clipped to the image (empty when no subject is known).
cv::Rect bodyRegion(const SubjectDetection& s, const cv::Size& size, double margin) {
  if (!s.found) return {};
  const double m = margin * s.head.height;
  const cv::Rect2d b = s.head | s.torso;
  return cv::Rect(static_cast<int>(b.x - m), static_cast<int>(b.y - m), static_cast<int>(b.width + 2 * m),
                  static_cast<int>(b.height + 2 * m)) & cv::Rect(0, 0, size.width, size.height);
}

Perception::Perception(PerceptionOptions options, std::unique_ptr<SubjectDetector> detector)
    : options_(std::move(options)),
      detector_(detector ? std::move(detector) : makeSubjectDetector(options_.detector)),
      motion_(options_.motion),
      limbs_(options_.limbs, options_.subject_faces_camera),
      motion_segmenter_(options_.segmenter),
      oracle_segmenter_(options_.segmenter.oracle_robot),
      light_(options_.light) {
  validate(options_);
  oracle_ = options_.segmenter.mode == "oracle";
}

void Perception::retune(const PerceptionOptions& options) {
  PerceptionOptions now = options_, next = options;
  const common::SettingGroup before = perceptionSettings(now), after = perceptionSettings(next);
  for (std::size_t i = 0; i < before.entries().size(); ++i) {
    const auto& e = after.entries()[i];
    if (!e.live && e.value_text != before.entries()[i].value_text)
      throw common::SettingError("perception: key '" + e.info.key + "' cannot change while perception runs (" +
                                 before.entries()[i].value_text + " -> " + e.value_text + "); restart with it");
  }
  validate(options);
  options_ = options;
  detector_->setOptions(options_.detector);
  motion_segmenter_.setOptions(options_.segmenter);
  light_.setOptions(options_.light);
}

void Perception::reset() {
  detector_->reset();
  motion_.reset();
  motion_segmenter_.reset();
  graph_.clearReference();
  was_moving_ = false;
  stream_size_ = cv::Size();
  stream_channels_ = 0;
}

void Perception::addPrimitiveEvent(const std::string& robot, const std::string& primitive, bool started,
                                   double stamp) {
  if (oracle_) oracle_segmenter_.addEvent(robot, primitive, started, stamp);
  if (options_.motion.own_robot.empty() || robot != options_.motion.own_robot) return;
  if (started) {
    own_motion_.emplace_back(stamp, std::numeric_limits<double>::infinity());
    while (own_motion_.size() > 8) own_motion_.pop_front();  // frames arrive in order; old intervals are done
  } else if (!own_motion_.empty() && std::isinf(own_motion_.back().second)) {
    own_motion_.back().second = stamp;
  }
}

bool Perception::ownMotionAt(double stamp) const {
  for (const auto& [start, end] : own_motion_)
    if (stamp >= start && stamp <= end) return true;
  return false;
}

PerceptionResult Perception::process(const cv::Mat& input, bool rgb, double stamp, std::uint32_t seq) {
  PerceptionResult r;
  const auto t0 = Clock::now();
  if (input.empty() || input.depth() != CV_8U || (input.channels() != 1 && input.channels() != 3 &&
                                                  input.channels() != 4)) {
    r.error = "expected an 8-bit image with 1, 3 or 4 channels";
    return r;
  }
  if (input.cols < options_.min_input_size || input.rows < options_.min_input_size) {
    r.error = "image " + std::to_string(input.cols) + "x" + std::to_string(input.rows) + " is smaller than " +
              "min_input_size " + std::to_string(options_.min_input_size);
    return r;
  }
  // Working image: colour without alpha, at the working width. Both steps only run for unusual inputs.
  cv::Mat img = input;
  if (img.channels() == 4) cv::cvtColor(img, img, rgb ? cv::COLOR_RGBA2RGB : cv::COLOR_BGRA2BGR);
  // One stream, one format: the background model and the detector keep state per pixel and channel. A frame with
  // another channel count than the stream's first is converted to it (a mono8 frame in an rgb8 stream killed the
  // manager); a new image size starts the pipeline afresh, as a new camera would.
  if (stream_size_ != img.size()) {
    if (!stream_size_.empty()) reset();
    stream_size_ = img.size();
    stream_channels_ = img.channels();
  } else if (img.channels() != stream_channels_) {
    cv::cvtColor(img, img, stream_channels_ == 1 ? (rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY)
                                                 : (rgb ? cv::COLOR_GRAY2RGB : cv::COLOR_GRAY2BGR));
  }
  if (options_.working_width > 0 && img.cols != options_.working_width) {
    r.scale = static_cast<double>(options_.working_width) / img.cols;
    cv::resize(img, img, cv::Size(), r.scale, r.scale, r.scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  r.image = img;
  r.rgb = rgb;
  // grey_buffer_ is only ever written by cvtColor; a grey input is used in place. (the member grey_ used to be both: after a
  // mono frame it viewed that message's buffer, and the next colour frame's cvtColor wrote into freed memory.)
  cv::Mat grey = img;
  if (img.channels() == 3) {
    cv::cvtColor(img, grey_buffer_, rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
    grey = grey_buffer_;
  }
  auto t = Clock::now();
  r.times.convert = msSince(t0);

  r.subject = detector_->detect(grey);
  r.times.detect = msSince(t);
  t = Clock::now();

  const bool own_motion = ownMotionAt(stamp);
  // Registration to the background's view (stabilisation, when on) leaves the observed body out.
  const cv::Rect body = options_.motion.stabilise_max_shift > 0
                            ? bodyRegion(r.subject, img.size(), options_.motion.stabilise_body_margin)
                            : cv::Rect();
  const cv::Mat& fg = motion_.apply(options_.motion.colour ? img : grey, stamp, own_motion, body);
  const cv::Rect region = motionRegion(r.subject, fg.size());
  bool region_moved = false;  // anything moved in the subject region before the jitter test (the limbs' cue)
  if (region.area() > 0) {
    // At least 5 px: jitter flicker is 1-3 px wide at any distance.
    const int k = r.subject.found && options_.motion.energy_opening > 0
                      ? std::max(5, static_cast<int>(options_.motion.energy_opening * r.subject.head.height) | 1)
                      : 1;
    if (k >= 3)
      cv::morphologyEx(fg(region), energy_mask_, cv::MORPH_OPEN,
                       cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
    else
      fg(region).copyTo(energy_mask_);
    region_moved = cv::countNonZero(energy_mask_) > 0;
    motion_.dropJitter(options_.motion.colour ? img : grey, region, energy_mask_);
    r.motion_energy = cv::countNonZero(energy_mask_) / static_cast<double>(region.area());
  }
  r.times.motion = msSince(t);
  t = Clock::now();

  // Segmentation before the graph: a gesture's first frame is already drawn in the gesture's subject frame.
  if (oracle_) {
    r.segments = oracle_segmenter_.update(stamp);
    r.in_gesture = oracle_segmenter_.inGesture();
    for (const auto& e : r.segments)
      if (e.phase == SegmentEvent::Phase::Started) graph_.setReference(r.subject);
    if (!r.in_gesture) graph_.clearReference();
  } else {
    // While the observer itself moves, what moves in its view is mostly itself (its arms, its camera): the
    // segmenter sees stillness, so no gesture of the other robot is started (or kept open) by its own motion.
    if (auto e = motion_segmenter_.update(stamp, own_motion ? 0.0 : r.motion_energy)) r.segments.push_back(*e);
    const bool moving = motion_segmenter_.moving();
    if (moving && !was_moving_) graph_.setReference(r.subject);  // onset = the gesture's start once confirmed
    if (!moving) graph_.clearReference();
    was_moving_ = moving;
    r.in_gesture = motion_segmenter_.inGesture();
  }

  const bool any_motion = region_moved;
  r.limbs = limbs_.extract(fg, r.subject, grey, any_motion && !motion_.warmingUp() ? &motion_.backgroundGrey() : nullptr);
  r.times.limbs = msSince(t);
  t = Clock::now();
  r.graph = graph_.build(r.subject, r.limbs, stamp, seq, r.motion_energy);
  r.times.graph = msSince(t);
  t = Clock::now();
  r.light = light_.read(img, rgb, r.subject);
  r.times.light = msSince(t);
  r.times.total = msSince(t0);
  r.ok = true;
  return r;
}

// --- debug image ---------------------------------------------------------------------------------------------------
cv::Mat drawDebug(const PerceptionResult& r) {
  cv::Mat out;
  if (r.image.empty()) return out;
  if (r.image.channels() == 1)
    cv::cvtColor(r.image, out, cv::COLOR_GRAY2BGR);
  else if (r.rgb)
    cv::cvtColor(r.image, out, cv::COLOR_RGB2BGR);
  else
    out = r.image.clone();
  const cv::Scalar yellow(0, 220, 255), cyan(255, 220, 0), green(0, 200, 0), magenta(255, 0, 255), white(255, 255, 255),
      red(0, 0, 255), blue(255, 80, 0), orange(0, 140, 255);
  const auto& s = r.subject;
  if (s.found) {
    cv::rectangle(out, s.head, yellow, 1);
    cv::rectangle(out, s.torso, s.torso_inferred ? cv::Scalar(160, 160, 0) : cyan, 1);
  }
  for (const Limb& l : r.limbs) {
    if (!l.found) continue;
    cv::polylines(out, l.contour, true, green, 1);
    for (const auto& p : l.hull) cv::circle(out, p, 2, magenta, cv::FILLED);
    cv::line(out, l.shoulder, l.elbow, white, 2, cv::LINE_AA);
    cv::line(out, l.elbow, l.hand, white, 2, cv::LINE_AA);
    cv::circle(out, l.elbow, 4, red, cv::FILLED);
    cv::circle(out, l.hand, 4, blue, cv::FILLED);
    for (const auto& d : l.details) cv::circle(out, d, 2, orange, cv::FILLED);
  }
  if (s.found) {
    const cv::Point2d hc(s.head.x + s.head.width / 2, s.head.y + s.head.height / 2);
    const cv::Point2d tc(s.torso.x + s.torso.width / 2, s.torso.y + s.torso.height / 2);
    cv::line(out, hc, tc, white, 2, cv::LINE_AA);
    for (const Limb& l : r.limbs)
      if (l.found) cv::line(out, tc, l.shoulder, white, 2, cv::LINE_AA);
  }
  char text[128];
  std::snprintf(text, sizeof text, "E %.3f %s", r.motion_energy, r.in_gesture ? "GESTURE" : "idle");
  cv::putText(out, text, {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, r.in_gesture ? red : white, 1, cv::LINE_AA);
  const char* led = r.light.colour == LedColour::Red ? "LED red" : r.light.colour == LedColour::Green ? "LED green"
                                                                                                      : "LED off";
  std::snprintf(text, sizeof text, "%s %.2f", led, r.light.confidence);
  cv::putText(out, text, {4, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.4, white, 1, cv::LINE_AA);
  return out;
}

}  // namespace gesture_learning::vision
