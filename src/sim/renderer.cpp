#include "gesture_learning/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gesture_learning::sim {

PinholeCamera PinholeCamera::fromFov(int width, int height, double hfov, double vfov) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = static_cast<float>(0.5 * width / std::tan(0.5 * hfov));
  c.fy = static_cast<float>(0.5 * height / std::tan(0.5 * vfov));
  c.cx = 0.5f * static_cast<float>(width) - 0.5f;
  c.cy = 0.5f * static_cast<float>(height) - 0.5f;
  return c;
}

namespace {

inline std::uint32_t hash32(std::uint32_t x) {  // lowbias32 (public domain integer hash)
  x ^= x >> 16; x *= 0x7feb352dU; x ^= x >> 15; x *= 0x846ca68bU; x ^= x >> 16;
  return x;
}

inline std::uint8_t toByte(float v) {
  v = v * 255.0f + 0.5f;
  return static_cast<std::uint8_t>(v <= 0.0f ? 0.0f : (v >= 255.0f ? 255.0f : v));
}

// Smallest ray parameter t > near at which the ray hits the shape, or +inf.
inline float intersect(ShapeKind kind, const Eigen::Vector3f& h, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                       float near_clip) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  switch (kind) {
    case ShapeKind::Sphere: {
      const float a = d.dot(d), b = o.dot(d), c = o.dot(o) - h.x() * h.x();
      const float disc = b * b - a * c;
      if (disc < 0.0f) return kInf;
      const float t = (-b - std::sqrt(disc)) / a;
      return t > near_clip ? t : kInf;
    }
    case ShapeKind::Box: {
      float tmin = near_clip, tmax = kInf;
      for (int i = 0; i < 3; ++i) {
        if (std::fabs(d[i]) < 1e-9f) {
          if (std::fabs(o[i]) > h[i]) return kInf;
          continue;
        }
        const float inv = 1.0f / d[i];
        float t1 = (-h[i] - o[i]) * inv, t2 = (h[i] - o[i]) * inv;
        if (t1 > t2) std::swap(t1, t2);
        tmin = std::max(tmin, t1);
        tmax = std::min(tmax, t2);
        if (tmin > tmax) return kInf;
      }
      // Ray starting inside the box: not drawn (the camera is never inside a solid).
      return tmin > near_clip ? tmin : kInf;
    }
    case ShapeKind::Cylinder: {
      const float r = h.x(), hl = h.y();
      float best = kInf;
      const float a = d.x() * d.x() + d.y() * d.y();
      if (a > 1e-12f) {
        const float b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
        const float disc = b * b - a * c;
        if (disc < 0.0f) return kInf;  // misses the infinite cylinder, so the caps too
        const float t = (-b - std::sqrt(disc)) / a;
        const float z = o.z() + t * d.z();
        if (t > near_clip && std::fabs(z) <= hl) best = t;
      }
      if (std::fabs(o.z()) > hl && std::fabs(d.z()) > 1e-12f) {
        const float zc = o.z() > 0 ? hl : -hl;
        const float t = (zc - o.z()) / d.z();
        if (t > near_clip && t < best) {
          const float x = o.x() + t * d.x(), y = o.y() + t * d.y();
          if (x * x + y * y <= r * r) best = t;
        }
      }
      return best;
    }
  }
  return kInf;
}

inline Eigen::Vector3f localNormal(ShapeKind kind, const Eigen::Vector3f& h, const Eigen::Vector3f& p) {
  switch (kind) {
    case ShapeKind::Sphere:
      return p / h.x();
    case ShapeKind::Box: {
      const Eigen::Vector3f q(std::fabs(p.x()) / h.x(), std::fabs(p.y()) / h.y(), std::fabs(p.z()) / h.z());
      int i = 0;
      if (q.y() > q[i]) i = 1;
      if (q.z() > q[i]) i = 2;
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[i] = p[i] > 0 ? 1.0f : -1.0f;
      return n;
    }
    case ShapeKind::Cylinder: {
      const float radial = std::sqrt(p.x() * p.x() + p.y() * p.y());
      if (std::fabs(p.z()) / h.y() > radial / h.x()) return Eigen::Vector3f(0, 0, p.z() > 0 ? 1.0f : -1.0f);
      return radial > 1e-9f ? Eigen::Vector3f(p.x() / radial, p.y() / radial, 0) : Eigen::Vector3f(1, 0, 0);
    }
  }
  return Eigen::Vector3f(0, 0, 1);
}

inline float boundingRadius(const RenderShape& s) {
  switch (s.kind) {
    case ShapeKind::Sphere: return s.half.x();
    case ShapeKind::Box: return s.half.norm();
    case ShapeKind::Cylinder: return std::sqrt(s.half.x() * s.half.x() + s.half.y() * s.half.y());
  }
  return s.half.norm();
}

// Normalised image coordinates (x/z, y/z) spanned by a shape's projection.
struct Extent {
  float xmin, xmax, ymin, ymax;
};

// Whether a bounding sphere (centre c in camera coordinates, radius rb) lies wholly outside one of the four side
// planes of the view frustum, as the robot's own body below its camera does.
inline bool outsideFrustum(const Eigen::Vector3f& c, float rb, const PinholeCamera& cam) {
  const int W = cam.width, H = cam.height;
  const float ifx = 1.0f / cam.fx, ify = 1.0f / cam.fy;
  bool outside = false;
  for (int side = 0; side < 4 && !outside; ++side) {
    const float bound = side == 0 ? (-0.5f - cam.cx) * ifx : side == 1 ? (W - 0.5f - cam.cx) * ifx
                      : side == 2 ? (-0.5f - cam.cy) * ify : (H - 0.5f - cam.cy) * ify;
    const float coord = side < 2 ? c.x() : c.y();
    // plane coord - bound * z = 0; inside is >= 0 for the low bounds, <= 0 for the high bounds
    const float dist = (side % 2 == 0 ? 1.0f : -1.0f) * (coord - bound * c.z()) / std::sqrt(1.0f + bound * bound);
    outside = dist < -rb;
  }
  return outside;
}

// A sphere's extent: each bound divides by the nearer or farther depth, whichever makes it wider.
inline Extent sphereExtent(const Eigen::Vector3f& c, float rb) {
  Extent e;
  const float zn = c.z() - rb, zf = c.z() + rb;
  const float xhi = c.x() + rb, xlo = c.x() - rb, yhi = c.y() + rb, ylo = c.y() - rb;
  e.xmax = xhi / (xhi >= 0 ? zn : zf), e.xmin = xlo / (xlo >= 0 ? zf : zn);
  e.ymax = yhi / (yhi >= 0 ? zn : zf), e.ymin = ylo / (ylo >= 0 ? zf : zn);
  return e;
}

// Boxes and cylinders: tighter than their bounding sphere, from the 8 corners of the shape's box (all in front of
// the camera, which the caller has checked).
inline Extent boxExtent(const RenderShape& s, const Eigen::Vector3f& c, const Eigen::Matrix3f& Rc,
                        const Eigen::Matrix3f& R) {
  Extent e;
  const Eigen::Matrix3f Rcs = Rc.transpose() * R;
  const Eigen::Vector3f h(s.half.x(), s.kind == ShapeKind::Cylinder ? s.half.x() : s.half.y(),
                          s.kind == ShapeKind::Cylinder ? s.half.y() : s.half.z());
  e.xmin = e.ymin = std::numeric_limits<float>::infinity();
  e.xmax = e.ymax = -e.xmin;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f q = c + Rcs * Eigen::Vector3f((corner & 1) ? h.x() : -h.x(), (corner & 2) ? h.y() : -h.y(),
                                                         (corner & 4) ? h.z() : -h.z());
    const float iz = 1.0f / q.z();
    e.xmin = std::min(e.xmin, q.x() * iz), e.xmax = std::max(e.xmax, q.x() * iz);
    e.ymin = std::min(e.ymin, q.y() * iz), e.ymax = std::max(e.ymax, q.y() * iz);
  }
  return e;
}

// Sensor noise: triangular, from a hash of the pixel and the seed, so a frame is reproducible and needs no state.
inline void addNoise(Eigen::Vector3f& colour, std::size_t i, float sigma, std::uint32_t seed) {
  const std::uint32_t h1 = hash32(static_cast<std::uint32_t>(i) * 3u + seed * 0x9e3779b9u);
  for (int c = 0; c < 3; ++c) {
    const std::uint32_t h2 = hash32(h1 + static_cast<std::uint32_t>(c) * 0x85ebca6bu);
    const float n2 = (static_cast<float>(h2 & 0xffff) + static_cast<float>(h2 >> 16)) / 65535.0f - 1.0f;
    colour[c] += sigma * n2;
  }
}

inline void writePixel(const RenderTarget& target, std::size_t i, const Eigen::Vector3f& colour, std::uint16_t tag) {
  std::uint8_t* px = target.rgb + 3 * i;
  px[0] = toByte(colour.x());
  px[1] = toByte(colour.y());
  px[2] = toByte(colour.z());
  if (target.tags) target.tags[i] = tag;
}

}  // namespace

// Per-shape data for one frame: the ray in the shape's frame is o_l + t * (M * (a, b, 1)).
struct Renderer::Prepared {
  Eigen::Matrix3f M;       // camera ray (optical coordinates) -> shape frame
  Eigen::Vector3f o;       // camera centre in the shape frame
  Eigen::Matrix3f R;       // shape frame -> world (for normals)
  const RenderShape* shape;
};

void Renderer::computeBackground(std::size_t i, const Eigen::Vector3f& dw, const Eigen::Vector3f& oc, const Room& room,
                                 const Eigen::Vector3f& L, const Lighting& light) {
  float t = std::numeric_limits<float>::infinity();
  int axis = 2;
  bool upper = false;
  for (int ax = 0; ax < 3; ++ax) {
    if (std::fabs(dw[ax]) < 1e-9f) continue;
    const bool up = dw[ax] > 0;
    const float ta = ((up ? room.max[ax] : room.min[ax]) - oc[ax]) / dw[ax];
    if (ta < t) t = ta, axis = ax, upper = up;
  }
  const Eigen::Vector3f hit = oc + t * dw;
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  n[axis] = upper ? -1.0f : 1.0f;  // faces point into the room
  Background& bg = background_[i];
  // Walls get half the direct light whatever their side: a room has bounce light, and a black wall behind the
  // robot would make the silhouette trivially easy.
  bg.shade = light.ambient + light.intensity * (axis == 2 ? std::max(0.0f, n.dot(L)) * 0.8f : 0.45f);
  bg.floor = axis == 2 && !upper;
  bg.x = hit.x();
  bg.y = hit.y();
  if (bg.floor) {
    bg.colour = room.floor_colour;
    if (room.tile > 0) {
      const int tx = static_cast<int>(std::floor(hit.x() / room.tile)), ty = static_cast<int>(std::floor(hit.y() / room.tile));
      if ((tx + ty) & 1) bg.colour *= 0.92f;
    }
  } else if (axis == 2) {
    bg.colour = room.ceiling_colour;
  } else {
    bg.colour = room.wall_colour;
    if (hit.z() < 0.08f) bg.colour *= 0.6f;  // a skirting board: a darker band at the bottom of every wall
  }
}

void Renderer::render(const std::vector<RenderShape>& shapes, const Room& room, const PinholeCamera& cam,
                      const Lighting& light, RenderTarget target) {
  const int W = cam.width, H = cam.height;
  if (W <= 0 || H <= 0 || target.width != W || target.height != H || !target.rgb)
    throw std::invalid_argument("Renderer: render target does not match the camera size");
  // The index buffer holds shape index + 1 in 16 bits.
  if (shapes.size() >= 65535) throw std::invalid_argument("Renderer: at most 65534 shapes per scene");
  const std::vector<Prepared> prepared = depthPass(shapes, cam);
  const Eigen::Vector3f L = -light.direction.normalized();
  if (!backgroundCached(room, cam, light)) cacheBackground(room, cam, light, L);
  shade(prepared, room, cam, light, L, target);
}

std::vector<Renderer::Prepared> Renderer::depthPass(const std::vector<RenderShape>& shapes, const PinholeCamera& cam) {
  const std::size_t N = static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height);
  depth_.assign(N, std::numeric_limits<float>::infinity());
  index_.assign(N, 0);
  const Eigen::Matrix3f Rc = cam.pose.linear();
  const Eigen::Vector3f oc = cam.pose.translation();
  std::vector<Prepared> prepared(shapes.size());
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const RenderShape& s = shapes[k];
    Prepared& p = prepared[k];
    p.shape = &s;
    p.R = s.pose.linear();
    p.M = p.R.transpose() * Rc;
    p.o = p.R.transpose() * (oc - s.pose.translation());
    PixelRect rect;
    if (screenRect(s, p.R, cam, rect)) rasterise(p, static_cast<std::uint16_t>(k + 1), rect, cam);
  }
  return prepared;
}

bool Renderer::screenRect(const RenderShape& s, const Eigen::Matrix3f& R, const PinholeCamera& cam, PixelRect& rect) {
  const int W = cam.width, H = cam.height;
  const Eigen::Matrix3f Rc = cam.pose.linear();
  const Eigen::Vector3f oc = cam.pose.translation();
  const Eigen::Vector3f c = Rc.transpose() * (s.pose.translation() - oc);
  // A hair larger than the shape, so that rounding never clips a silhouette.
  const float rb = boundingRadius(s) * 1.01f + 1e-4f;
  if (c.z() + rb <= cam.near_clip) return false;  // entirely behind the camera
  if (outsideFrustum(c, rb, cam)) return false;
  rect = {0, W - 1, 0, H - 1};
  if (c.z() - rb <= cam.near_clip) return true;  // straddles the near plane: its projection is unbounded
  const Extent e = s.kind == ShapeKind::Sphere ? sphereExtent(c, rb) : boxExtent(s, c, Rc, R);
  rect.u0 = std::max(0, static_cast<int>(std::floor(cam.cx + cam.fx * e.xmin)));
  rect.u1 = std::min(W - 1, static_cast<int>(std::ceil(cam.cx + cam.fx * e.xmax)));
  rect.v0 = std::max(0, static_cast<int>(std::floor(cam.cy + cam.fy * e.ymin)));
  rect.v1 = std::min(H - 1, static_cast<int>(std::ceil(cam.cy + cam.fy * e.ymax)));
  return rect.u0 <= rect.u1 && rect.v0 <= rect.v1;
}

void Renderer::rasterise(const Prepared& p, std::uint16_t id, const PixelRect& rect, const PinholeCamera& cam) {
  const int W = cam.width;
  const float ifx = 1.0f / cam.fx, ify = 1.0f / cam.fy;
  const RenderShape& s = *p.shape;
  // Stepping the ray along a row is one vector add, not a matrix product per pixel.
  const Eigen::Vector3f du = p.M.col(0) * ifx;
  for (int v = rect.v0; v <= rect.v1; ++v) {
    const float b = (static_cast<float>(v) - cam.cy) * ify;
    Eigen::Vector3f d = p.M.col(0) * ((static_cast<float>(rect.u0) - cam.cx) * ifx) + p.M.col(1) * b + p.M.col(2);
    float* zrow = &depth_[static_cast<std::size_t>(v) * W];
    std::uint16_t* irow = &index_[static_cast<std::size_t>(v) * W];
    for (int u = rect.u0; u <= rect.u1; ++u, d += du) {
      const float t = intersect(s.kind, s.half, p.o, d, cam.near_clip);
      if (t < zrow[u]) {
        zrow[u] = t;
        irow[u] = id;
      }
    }
  }
}

// The room is the background: the ray leaves the room box through exactly one face. Its colour per pixel only
// changes when the camera, the room or the light does, so it is cached between frames (a still robot's camera
// saves most of the shading); the blob shadows move with the robots and are applied every frame.
bool Renderer::backgroundCached(const Room& room, const PinholeCamera& cam, const Lighting& light) const {
  const std::size_t N = static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height);
  return background_.size() == N && bg_pose_ == cam.pose.matrix() &&
         bg_fx_ == cam.fx && bg_fy_ == cam.fy && bg_cx_ == cam.cx && bg_cy_ == cam.cy &&
         bg_room_min_ == room.min && bg_room_max_ == room.max && bg_floor_ == room.floor_colour &&
         bg_wall_ == room.wall_colour && bg_ceiling_ == room.ceiling_colour && bg_tile_ == room.tile &&
         bg_light_ == Eigen::Vector4f(light.direction.x(), light.direction.y(), light.direction.z(), light.intensity) &&
         bg_ambient_ == light.ambient;
}

void Renderer::cacheBackground(const Room& room, const PinholeCamera& cam, const Lighting& light,
                               const Eigen::Vector3f& L) {
  const int W = cam.width, H = cam.height;
  const Eigen::Matrix3f Rc = cam.pose.linear();
  const Eigen::Vector3f oc = cam.pose.translation();
  const float ifx = 1.0f / cam.fx, ify = 1.0f / cam.fy;
  background_.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
  bg_pose_ = cam.pose.matrix();
  bg_fx_ = cam.fx, bg_fy_ = cam.fy, bg_cx_ = cam.cx, bg_cy_ = cam.cy;
  bg_room_min_ = room.min, bg_room_max_ = room.max;
  bg_floor_ = room.floor_colour, bg_wall_ = room.wall_colour, bg_ceiling_ = room.ceiling_colour, bg_tile_ = room.tile;
  bg_light_ = Eigen::Vector4f(light.direction.x(), light.direction.y(), light.direction.z(), light.intensity);
  bg_ambient_ = light.ambient;
  for (int v = 0; v < H; ++v) {   // every pixel: the robots move, so any pixel may show the room next frame
    const float b = (static_cast<float>(v) - cam.cy) * ify;
    for (int u = 0; u < W; ++u)
      computeBackground(static_cast<std::size_t>(v) * W + u, Rc * Eigen::Vector3f((static_cast<float>(u) - cam.cx) * ifx, b, 1.0f),
                        oc, room, L, light);
  }
}

// Lambert plus a Blinn highlight (only where the light reaches), then the LEDs' own light.
Eigen::Vector3f Renderer::shadeSurface(const Prepared& p, float a, float b, const Eigen::Vector3f& dw, float t,
                                       const Eigen::Vector3f& L, const Lighting& light) {
  const RenderShape& s = *p.shape;
  const Eigen::Vector3f dl = p.M * Eigen::Vector3f(a, b, 1.0f);
  const Eigen::Vector3f pl = p.o + t * dl;
  const Eigen::Vector3f n = p.R * localNormal(s.kind, s.half, pl);
  const float diff = std::max(0.0f, n.dot(L));
  const Eigen::Vector3f view = -dw.normalized();
  const Eigen::Vector3f hv = (L + view).normalized();
  float sp = std::max(0.0f, n.dot(hv));
  sp *= sp; sp *= sp; sp *= sp; sp *= sp;  // ^16
  return s.colour * (light.ambient + light.intensity * diff) +
         Eigen::Vector3f::Constant(light.specular * light.intensity * sp * (diff > 0 ? 1.0f : 0.0f)) + s.emissive;
}

Eigen::Vector3f Renderer::shadeRoom(const Background& bg, const Room& room) {
  Eigen::Vector3f colour = bg.colour;
  float shade = bg.shade;
  if (bg.floor)
    for (const Eigen::Vector3f& blob : room.blobs) {
      const float dx = bg.x - blob.x(), dy = bg.y - blob.y();
      const float f = 1.0f - (dx * dx + dy * dy) / (blob.z() * blob.z());
      if (f > 0) shade *= 1.0f - 0.45f * f;
    }
  colour *= shade;
  return colour;
}

void Renderer::shade(const std::vector<Prepared>& prepared, const Room& room, const PinholeCamera& cam,
                     const Lighting& light, const Eigen::Vector3f& L, RenderTarget target) const {
  const int W = cam.width, H = cam.height;
  const Eigen::Matrix3f Rc = cam.pose.linear();
  const float ifx = 1.0f / cam.fx, ify = 1.0f / cam.fy;
  const float sigma = light.noise_sigma * 2.449490f / 255.0f;  // triangular on [-1,1] has std 1/sqrt(6)
  for (int v = 0; v < H; ++v) {
    const float b = (static_cast<float>(v) - cam.cy) * ify;
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const float a = (static_cast<float>(u) - cam.cx) * ifx;
      const Eigen::Vector3f dw = Rc * Eigen::Vector3f(a, b, 1.0f);
      Eigen::Vector3f colour;
      std::uint16_t tag = 0;
      const std::uint16_t k = index_[i];
      if (k) {
        const Prepared& p = prepared[k - 1];
        colour = shadeSurface(p, a, b, dw, depth_[i], L, light);
        tag = p.shape->tag;
      } else {
        colour = shadeRoom(background_[i], room);
      }
      if (sigma > 0) addNoise(colour, i, sigma, light.noise_seed);
      writePixel(target, i, colour, tag);
    }
  }
}

}  // namespace gesture_learning::sim
