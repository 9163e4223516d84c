#include "gesture_learning/vision/limbs.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace gesture_learning::vision {
namespace {

double dist(const cv::Point2d& a, const cv::Point2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

cv::Rect toRect(const cv::Rect2d& r, const cv::Size& size) {
  cv::Rect i(static_cast<int>(std::floor(r.x)), static_cast<int>(std::floor(r.y)), static_cast<int>(std::ceil(r.width)),
             static_cast<int>(std::ceil(r.height)));
  return i & cv::Rect(0, 0, size.width, size.height);
}

cv::Rect2d grown(const cv::Rect2d& r, double m) { return {r.x - m, r.y - m, r.width + 2 * m, r.height + 2 * m}; }

double edgeEnergy(const cv::Mat& grey, const cv::Rect& window) {
  cv::Mat gx, gy;
  cv::Sobel(grey(window), gx, CV_32F, 1, 0, 3);
  cv::Sobel(grey(window), gy, CV_32F, 0, 1, 3);
  return cv::sum(cv::abs(gx))[0] + cv::sum(cv::abs(gy))[0];
}

// Convexity defects as cv::convexityDefects defines them (start, end, farthest point, depth * 256).
std::vector<cv::Vec4i> scanDefects(const std::vector<cv::Point>& ct, std::vector<int> hull) {
  std::vector<cv::Vec4i> out;
  std::sort(hull.begin(), hull.end());
  const int n = static_cast<int>(ct.size()), m = static_cast<int>(hull.size());
  for (int i = 0; i < m; ++i) {
    const int a = hull[i], b = hull[(i + 1) % m];
    const cv::Point2d pa = ct[a], ab = cv::Point2d(ct[b]) - pa;
    const double nab = std::hypot(ab.x, ab.y);
    if (nab < 1e-6) continue;
    double best = 0;
    int far = -1;
    for (int k = (a + 1) % n; k != b; k = (k + 1) % n) {
      const double d = std::abs(ab.x * (ct[k].y - pa.y) - ab.y * (ct[k].x - pa.x)) / nab;
      if (d > best) best = d, far = k;
    }
    if (far >= 0) out.push_back({a, b, far, static_cast<int>(best * 256)});
  }
  return out;
}

// The shoulder-hand chord of one limb: t(p) is where p projects onto it (0 at the shoulder, 1 at the hand).
struct Chord {
  cv::Point2d shoulder, v;
  double L2;
  Chord(const cv::Point2d& shoulder, const cv::Point2d& hand)
      : shoulder(shoulder), v(hand - shoulder), L2(std::max(1e-6, v.dot(v))) {}
  double t(const cv::Point2d& p) const { return (p - shoulder).dot(v) / L2; }
  cv::Point2d at(double t) const { return shoulder + t * v; }
};

// A hull point of a candidate region, ranked by its distance d from the shoulder.
struct Tip {
  double d;
  int contour;
  cv::Point p;
};

// A background-subtraction ghost has its edges in the background, the real limb in the current frame.
bool isReal(const LimbOptions& o, const cv::Point& p, double head, const cv::Mat& grey, const cv::Mat* bg) {
  if (!bg || bg->empty()) return true;
  const int r = std::max(2, static_cast<int>(o.ghost_window * head + 0.5));
  const cv::Rect w = cv::Rect(p.x - r, p.y - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, grey.cols, grey.rows);
  if (w.width < 3 || w.height < 3) return true;
  return edgeEnergy(grey, w) >= o.ghost_ratio * edgeEnergy(*bg, w);
}

// Where limbs can be: within reach of the torso, from above the head to a little below the torso.
cv::Rect searchZone(const LimbOptions& o, const SubjectDetection& s, double h, const cv::Size& size) {
  const cv::Rect2d& T = s.torso;
  const double reach = o.max_reach * h;
  return toRect({T.x - reach, s.head.y - reach, T.width + 2 * reach,
                 T.y + T.height + o.max_below_torso * h - (s.head.y - reach)},
                size);
}

// The limb mask: moving pixels near the subject, without the head (its motion is not a limb) and the torso.
cv::Mat limbMask(const cv::Mat& foreground, const cv::Rect& zone, const SubjectDetection& s, double h) {
  cv::Mat mask = foreground(zone).clone();
  for (const cv::Rect2d& r : {grown(s.head, 0.1 * h), s.torso}) {
    const cv::Rect cut = toRect({r.x - zone.x, r.y - zone.y, r.width, r.height}, mask.size());
    if (cut.area() > 0) mask(cut).setTo(0);
  }
  return mask;
}

// Hull points of every sizeable region that originates from the torso, farthest from the shoulder first.
std::vector<Tip> handCandidates(const LimbOptions& o, const std::vector<std::vector<cv::Point>>& contours,
                                const cv::Rect2d& touch, const cv::Point2d& shoulder, double h) {
  std::vector<Tip> tips;
  for (int c = 0; c < static_cast<int>(contours.size()); ++c) {
    const auto& ct = contours[c];
    if (cv::contourArea(ct) < o.min_area * h * h) continue;
    const bool touches = std::any_of(ct.begin(), ct.end(), [&](const cv::Point& p) { return touch.contains(p); });
    if (!touches) continue;
    std::vector<cv::Point> hull;
    cv::convexHull(ct, hull);
    for (const auto& p : hull) tips.push_back({dist(p, shoulder), c, p});
  }
  std::sort(tips.begin(), tips.end(), [](const Tip& a, const Tip& b) { return a.d > b.d; });
  return tips;
}

// The farthest tip that passes the ghost test; if none does, the farthest one with a low confidence, since the hand
// may be where the background model thinks it was.
const Tip& chooseHand(const LimbOptions& o, const std::vector<Tip>& tips, double h, const cv::Mat& grey,
                      const cv::Mat* background_grey, double& confidence) {
  confidence = 1.0;
  for (const Tip& t : tips) {
    if (t.d < 0.5 * h) break;  // too close to the shoulder to be a hand
    if (isReal(o, t.p, h, grey, background_grey)) return t;
  }
  confidence = 0.3;
  return tips.front();
}

// The part of the contour along the shoulder-hand chord: a ghost or another limb joined at the shoulder would
// otherwise span the hull and hide the elbow's defect.
std::vector<cv::Point> armContour(const std::vector<cv::Point>& full, const Chord& chord, double length, double h) {
  const double corridor = std::max(0.9 * h, 0.5 * length);
  std::vector<cv::Point> ct;
  ct.reserve(full.size());
  for (const auto& p : full) {
    const double t = std::clamp(chord.t(p), 0.0, 1.0);
    // Near the shoulder the arm is only its own thickness wide; anything wider there is a ghost or the armpit.
    if (dist(p, chord.at(t)) <= (t < 0.15 ? 0.45 * h : corridor)) ct.push_back(p);
  }
  if (ct.size() < 4) ct = full;
  return ct;
}

std::vector<cv::Vec4i> defectsOf(const std::vector<cv::Point>& ct) {
  std::vector<int> hull_idx;
  std::vector<cv::Vec4i> defects;
  if (ct.size() < 4) return defects;
  cv::convexHull(ct, hull_idx, false, false);
  try {
    if (hull_idx.size() >= 3) cv::convexityDefects(ct, hull_idx, defects);
  } catch (const cv::Exception&) {
    // cv::convexityDefects rejects self-intersecting polygons, which the corridor cut can produce; the same
    // defects are then found by scanning the contour between consecutive hull vertices.
    defects = scanDefects(ct, hull_idx);
  }
  return defects;
}

// A defect's farthest point and depth, measured where an elbow can be (strictly between shoulder and hand).
struct Bend {
  cv::Point2d far;
  double depth, t;
};

Bend elbowBend(const cv::Vec4i& d, const std::vector<cv::Point>& ct, const Chord& chord) {
  Bend bend{ct[d[2]], d[3] / 256.0, 0};
  bend.t = chord.t(bend.far);
  if (bend.t > 0.15 && bend.t < 0.85) return bend;
  // One defect can span the armpit and the inner elbow; the elbow is the deepest point between shoulder and hand,
  // so rescan the defect's stretch of contour within that range.
  const int n = static_cast<int>(ct.size());
  const cv::Point2d a = ct[d[0]], b = ct[d[1]];
  const cv::Point2d ab = b - a;
  const double nab = std::max(1e-6, std::hypot(ab.x, ab.y));
  bend.depth = 0;
  for (int k = d[0]; k != d[1]; k = (k + 1) % n) {
    const cv::Point2d q = ct[k];
    const double tq = chord.t(q);
    if (tq <= 0.15 || tq >= 0.85) continue;
    const double dq = std::abs(ab.x * (q.y - a.y) - ab.y * (q.x - a.x)) / nab;
    if (dq > bend.depth) bend.depth = dq, bend.far = q, bend.t = tq;
  }
  return bend;
}

// The elbow is the deepest defect between shoulder and hand, pushed from the defect's floor to the arm's middle;
// without one the arm is taken as straight.
void placeElbow(const LimbOptions& o, Limb& limb, const std::vector<cv::Point>& ct,
                const std::vector<cv::Vec4i>& defects, const Chord& chord, double thickness, double h) {
  double best_depth = 0;
  for (const auto& d : defects) {
    const Bend bend = elbowBend(d, ct, chord);
    if (bend.t > 0.15 && bend.t < 0.85 && bend.depth >= o.elbow_min_depth * h && bend.depth > best_depth) {
      const cv::Point2d out = bend.far - chord.at(bend.t);
      const double n = std::hypot(out.x, out.y);
      best_depth = bend.depth;
      limb.elbow = n > 1e-6 ? bend.far + out * (thickness / 2 / n) : bend.far;
      limb.elbow_from_defect = true;
      limb.elbow_confidence = std::min(1.0, bend.depth / (0.4 * h));
    }
  }
  if (!limb.elbow_from_defect) {
    limb.elbow = chord.at(0.52);  // straight arm: upper arm a little longer than the forearm
    limb.elbow_confidence = 0.3;
  }
}

// Fingertip-like points: the hull ends of shallow defects near the hand, merged when closer than a finger's
// width, those nearest the hand kept.
void placeDetails(const LimbOptions& o, Limb& limb, const std::vector<cv::Point>& ct,
                  const std::vector<cv::Vec4i>& defects, double h) {
  std::vector<cv::Point2d> details;
  const double zone = o.detail_zone * limb.length;
  for (const auto& d : defects) {
    const double depth = d[3] / 256.0;
    if (depth >= o.detail_min_depth * h && depth <= o.detail_max_depth * h && dist(ct[d[2]], limb.hand) < zone)
      for (const int k : {d[0], d[1]})
        if (dist(ct[k], limb.hand) < zone) details.push_back(ct[k]);
  }
  std::sort(details.begin(), details.end(),
            [&](const cv::Point2d& a, const cv::Point2d& b) { return dist(a, limb.hand) < dist(b, limb.hand); });
  for (const auto& p : details) {
    bool merged = false;
    for (auto& q : limb.details)
      if (dist(p, q) < 0.12 * h) {
        q = (q + p) * 0.5;
        merged = true;
        break;
      }
    if (!merged && static_cast<int>(limb.details.size()) < o.max_details) limb.details.push_back(p);
  }
}

// Hand, elbow and details of one limb from its region's contour and the chosen hand tip.
void traceLimb(const LimbOptions& o, Limb& limb, const std::vector<cv::Point>& full, const Tip& hand,
               double confidence, double h) {
  limb.found = true;
  limb.contour = full;
  limb.hand = hand.p;
  limb.length = hand.d;
  const double area = cv::contourArea(full);
  limb.hand_confidence = confidence * std::min(1.0, area / (0.5 * h * h)) * std::min(1.0, limb.length / (1.2 * h));
  const Chord chord(limb.shoulder, limb.hand);
  const std::vector<cv::Point> ct = armContour(full, chord, limb.length, h);
  const double thickness = std::clamp(2.0 * area / std::max(1.0, cv::arcLength(full, true)), 0.1 * h, 0.5 * h);
  cv::convexHull(ct, limb.hull);
  const std::vector<cv::Vec4i> defects = defectsOf(ct);
  placeElbow(o, limb, ct, defects, chord, thickness, h);
  placeDetails(o, limb, ct, defects, h);
}

}  // namespace

LimbExtractor::LimbExtractor(LimbOptions options, bool subject_faces_camera)
    : options_(options), faces_camera_(subject_faces_camera) {}

std::array<cv::Point2d, 2> LimbExtractor::shoulders(const SubjectDetection& s) const {
  const double y = s.torso.y + options_.shoulder_drop * s.torso.height;
  const cv::Point2d image_left(s.torso.x, y), image_right(s.torso.x + s.torso.width, y);
  if (faces_camera_) return {image_right, image_left};
  return {image_left, image_right};
}

Limbs LimbExtractor::extract(const cv::Mat& foreground, const SubjectDetection& subject, const cv::Mat& grey,
                             const cv::Mat* background_grey) const {
  Limbs limbs;
  if (!subject.found || foreground.empty()) return limbs;
  const auto sh = shoulders(subject);
  for (int side = 0; side < 2; ++side) limbs[side].shoulder = sh[side];  // even without a limb
  const double h = std::max(2.0, subject.head.height);
  const cv::Rect zone = searchZone(options_, subject, h, foreground.size());
  if (zone.area() == 0) return limbs;
  const cv::Mat mask = limbMask(foreground, zone, subject, h);
  const cv::Rect2d& T = subject.torso;
  const cv::Rect2d touch = grown(T, options_.touch_margin * h);
  // One limb per image half, split at the torso's centre line.
  const int split = std::clamp(static_cast<int>(std::lround(T.x + T.width / 2 - zone.x)), 0, zone.width);
  for (int image_half = 0; image_half < 2; ++image_half) {
    const cv::Rect half = image_half == 0 ? cv::Rect(0, 0, split, zone.height)
                                          : cv::Rect(split, 0, zone.width - split, zone.height);
    if (half.area() == 0) continue;
    const int side = (image_half == 1) == faces_camera_ ? 0 : 1;  // image right = subject's left when facing
    Limb& limb = limbs[side];
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask(half), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE,
                     cv::Point(zone.x + half.x, zone.y + half.y));
    const std::vector<Tip> tips = handCandidates(options_, contours, touch, limb.shoulder, h);
    if (tips.empty()) continue;
    double confidence;
    const Tip& hand = chooseHand(options_, tips, h, grey, background_grey, confidence);
    traceLimb(options_, limb, contours[hand.contour], hand, confidence, h);
  }
  return limbs;
}

}  // namespace gesture_learning::vision
