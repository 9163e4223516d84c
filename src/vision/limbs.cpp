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

}  // namespace

LimbExtractor::LimbExtractor(LimbOptions options, bool subject_faces_camera)
    : options_(options), faces_camera_(subject_faces_camera) {}

std::array<cv::Point2d, 2> LimbExtractor::shoulders(const SubjectDetection& s) const {
  const double y = s.torso.y + options_.shoulder_drop * s.torso.height;
  const cv::Point2d image_left(s.torso.x, y), image_right(s.torso.x + s.torso.width, y);
  if (faces_camera_) return {image_right, image_left};
  return {image_left, image_right};
}

bool LimbExtractor::isReal(const cv::Point& p, double head, const cv::Mat& grey, const cv::Mat* bg) const {
  if (!bg || bg->empty()) return true;
  const int r = std::max(2, static_cast<int>(options_.ghost_window * head + 0.5));
  const cv::Rect w = cv::Rect(p.x - r, p.y - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, grey.cols, grey.rows);
  if (w.width < 3 || w.height < 3) return true;
  return edgeEnergy(grey, w) >= options_.ghost_ratio * edgeEnergy(*bg, w);
}

Limbs LimbExtractor::extract(const cv::Mat& foreground, const SubjectDetection& subject, const cv::Mat& grey,
                             const cv::Mat* background_grey) const {
  Limbs limbs;
  if (!subject.found || foreground.empty()) return limbs;
  for (int side = 0; side < 2; ++side) limbs[side].shoulder = shoulders(subject)[side];  // even without a limb
  const double h = std::max(2.0, subject.head.height);
  const cv::Rect2d& T = subject.torso;
  const cv::Size size = foreground.size();
  const double reach = options_.max_reach * h;
  const cv::Rect zone = toRect({T.x - reach, subject.head.y - reach, T.width + 2 * reach,
                                T.y + T.height + options_.max_below_torso * h - (subject.head.y - reach)},
                               size);
  if (zone.area() == 0) return limbs;
  // The limb mask: moving pixels near the subject, without the head (its motion is not a limb) and the torso.
  cv::Mat mask = foreground(zone).clone();
  for (const cv::Rect2d& r : {grown(subject.head, 0.1 * h), T}) {
    const cv::Rect cut = toRect({r.x - zone.x, r.y - zone.y, r.width, r.height}, mask.size());
    if (cut.area() > 0) mask(cut).setTo(0);
  }
  const auto sh = shoulders(subject);
  const cv::Rect2d touch = grown(T, options_.touch_margin * h);
  const int split = std::clamp(static_cast<int>(std::lround(T.x + T.width / 2 - zone.x)), 0, zone.width);
  for (int image_half = 0; image_half < 2; ++image_half) {
    const cv::Rect half = image_half == 0 ? cv::Rect(0, 0, split, zone.height)
                                          : cv::Rect(split, 0, zone.width - split, zone.height);
    if (half.area() == 0) continue;
    const int side = (image_half == 1) == faces_camera_ ? 0 : 1;  // image right = subject's left when facing
    Limb& limb = limbs[side];
    limb.shoulder = sh[side];
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask(half), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE,
                     cv::Point(zone.x + half.x, zone.y + half.y));
    // Hull points of every contour that originates from the torso, farthest from the shoulder first.
    struct Tip { double d; int contour; cv::Point p; };
    std::vector<Tip> tips;
    for (int c = 0; c < static_cast<int>(contours.size()); ++c) {
      const auto& ct = contours[c];
      if (cv::contourArea(ct) < options_.min_area * h * h) continue;
      const bool touches = std::any_of(ct.begin(), ct.end(), [&](const cv::Point& p) { return touch.contains(p); });
      if (!touches) continue;
      std::vector<cv::Point> hull;
      cv::convexHull(ct, hull);
      for (const auto& p : hull) tips.push_back({dist(p, limb.shoulder), c, p});
    }
    if (tips.empty()) continue;
    std::sort(tips.begin(), tips.end(), [](const Tip& a, const Tip& b) { return a.d > b.d; });
    const Tip* chosen = nullptr;
    for (const Tip& t : tips) {
      if (t.d < 0.5 * h) break;  // too close to the shoulder to be a hand
      if (isReal(t.p, h, grey, background_grey)) {
        chosen = &t;
        break;
      }
    }
    double confidence = 1.0;
    if (!chosen) {
      chosen = &tips.front();
      confidence = 0.3;  // only ghost-like tips: the hand may be where the background model thinks it was
    }
    const auto& full = contours[chosen->contour];
    limb.found = true;
    limb.contour = full;
    limb.hand = chosen->p;
    limb.length = chosen->d;
    const double area = cv::contourArea(full);
    limb.hand_confidence = confidence * std::min(1.0, area / (0.5 * h * h)) * std::min(1.0, limb.length / (1.2 * h));

    // Elbow and details from the convexity defects, on the part of the contour along the shoulder-hand chord: a
    // ghost or another limb joined at the shoulder would otherwise span the hull and hide the elbow's defect.
    const cv::Point2d chord = limb.hand - limb.shoulder;
    const double L2 = std::max(1e-6, chord.dot(chord));
    const double corridor = std::max(0.9 * h, 0.5 * limb.length);
    std::vector<cv::Point> ct;
    ct.reserve(full.size());
    for (const auto& p : full) {
      const double t = std::clamp((cv::Point2d(p) - limb.shoulder).dot(chord) / L2, 0.0, 1.0);
      // Near the shoulder the arm is only its own thickness wide; anything wider there is a ghost or the armpit.
      if (dist(p, limb.shoulder + t * chord) <= (t < 0.15 ? 0.45 * h : corridor)) ct.push_back(p);
    }
    if (ct.size() < 4) ct = full;
    const double thickness = std::clamp(2.0 * area / std::max(1.0, cv::arcLength(full, true)), 0.1 * h, 0.5 * h);
    std::vector<int> hull_idx;
    std::vector<cv::Vec4i> defects;
    cv::convexHull(ct, limb.hull);
    if (ct.size() >= 4) {
      cv::convexHull(ct, hull_idx, false, false);
      try {
        if (hull_idx.size() >= 3) cv::convexityDefects(ct, hull_idx, defects);
      } catch (const cv::Exception&) {
        // cv::convexityDefects rejects self-intersecting polygons, which the corridor cut can produce; the same
        // defects are then found by scanning the contour between consecutive hull vertices.
        defects = scanDefects(ct, hull_idx);
      }
    }
    double best_depth = 0;
    std::vector<cv::Point2d> details;
    const int n = static_cast<int>(ct.size());
    for (const auto& d : defects) {
      cv::Point2d far = ct[d[2]];
      double depth = d[3] / 256.0;
      double t = (far - limb.shoulder).dot(chord) / L2;
      if (t <= 0.15 || t >= 0.85) {
        // One defect can span the armpit and the inner elbow; the elbow is the deepest point between shoulder and
        // hand, so rescan the defect's stretch of contour within that range.
        const cv::Point2d a = ct[d[0]], b = ct[d[1]];
        const cv::Point2d ab = b - a;
        const double nab = std::max(1e-6, std::hypot(ab.x, ab.y));
        depth = 0;
        for (int k = d[0]; k != d[1]; k = (k + 1) % n) {
          const cv::Point2d q = ct[k];
          const double tq = (q - limb.shoulder).dot(chord) / L2;
          if (tq <= 0.15 || tq >= 0.85) continue;
          const double dq = std::abs(ab.x * (q.y - a.y) - ab.y * (q.x - a.x)) / nab;
          if (dq > depth) depth = dq, far = q, t = tq;
        }
      }
      if (t > 0.15 && t < 0.85 && depth >= options_.elbow_min_depth * h && depth > best_depth) {
        const cv::Point2d foot = limb.shoulder + t * chord;
        const cv::Point2d out = far - foot;
        const double n = std::hypot(out.x, out.y);
        best_depth = depth;
        limb.elbow = n > 1e-6 ? far + out * (thickness / 2 / n) : far;
        limb.elbow_from_defect = true;
        limb.elbow_confidence = std::min(1.0, depth / (0.4 * h));
      }
      const cv::Point2d far0 = ct[d[2]];
      const double depth0 = d[3] / 256.0;
      if (depth0 >= options_.detail_min_depth * h && depth0 <= options_.detail_max_depth * h &&
          dist(far0, limb.hand) < options_.detail_zone * limb.length)
        for (const int k : {d[0], d[1]})
          if (dist(ct[k], limb.hand) < options_.detail_zone * limb.length) details.push_back(ct[k]);
    }
    if (!limb.elbow_from_defect) {
      limb.elbow = limb.shoulder + 0.52 * chord;  // straight arm: upper arm a little longer than the forearm
      limb.elbow_confidence = 0.3;
    }
    // Merge detail points closer than a finger's width; keep those nearest the hand.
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
      if (!merged && static_cast<int>(limb.details.size()) < options_.max_details) limb.details.push_back(p);
    }
  }
  return limbs;
}

}  // namespace gesture_learning::vision
