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

// Per-shape data for one frame: the ray in the shape's frame is o_l + t * (M * (a, b, 1)).
struct Prepared {
  Eigen::Matrix3f M;       // camera ray (optical coordinates) -> shape frame
  Eigen::Vector3f o;       // camera centre in the shape frame
  Eigen::Matrix3f R;       // shape frame -> world (for normals)
  const RenderShape* shape;
};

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

}  // namespace

void Renderer::render(const std::vector<RenderShape>& shapes, const Room& room, const PinholeCamera& cam,
                      const Lighting& light, RenderTarget target) {
  const int W = cam.width, H = cam.height;
  if (W <= 0 || H <= 0 || target.width != W || target.height != H || !target.rgb)
    throw std::invalid_argument("Renderer: render target does not match the camera size");
  if (shapes.size() >= 65535) throw std::invalid_argument("Renderer: at most 65534 shapes per scene");
  const std::size_t N = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  depth_.assign(N, std::numeric_limits<float>::infinity());
  index_.assign(N, 0);

  const Eigen::Matrix3f Rc = cam.pose.linear();
  const Eigen::Vector3f oc = cam.pose.translation();
  const float ifx = 1.0f / cam.fx, ify = 1.0f / cam.fy;

  // Pass 1: depth test of every shape over the pixels of its projected bounding sphere.
  std::vector<Prepared> prepared(shapes.size());
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const RenderShape& s = shapes[k];
    Prepared& p = prepared[k];
    p.shape = &s;
    p.R = s.pose.linear();
    p.M = p.R.transpose() * Rc;
    p.o = p.R.transpose() * (oc - s.pose.translation());
    const Eigen::Vector3f c = Rc.transpose() * (s.pose.translation() - oc);
    const float rb = boundingRadius(s) * 1.01f + 1e-4f;
    if (c.z() + rb <= cam.near_clip) continue;  // entirely behind the camera
    // Frustum culling: outside one of the four side planes (e.g. the robot's own body below its camera).
    bool outside = false;
    for (int side = 0; side < 4 && !outside; ++side) {
      const float bound = side == 0 ? (-0.5f - cam.cx) * ifx : side == 1 ? (W - 0.5f - cam.cx) * ifx
                        : side == 2 ? (-0.5f - cam.cy) * ify : (H - 0.5f - cam.cy) * ify;
      const float coord = side < 2 ? c.x() : c.y();
      // plane coord - bound * z = 0; inside is >= 0 for the low bounds, <= 0 for the high bounds
      const float dist = (side % 2 == 0 ? 1.0f : -1.0f) * (coord - bound * c.z()) / std::sqrt(1.0f + bound * bound);
      outside = dist < -rb;
    }
    if (outside) continue;
    int u0 = 0, u1 = W - 1, v0 = 0, v1 = H - 1;
    if (c.z() - rb > cam.near_clip) {
      float xmin, xmax, ymin, ymax;
      if (s.kind == ShapeKind::Sphere) {
        const float zn = c.z() - rb, zf = c.z() + rb;
        const float xhi = c.x() + rb, xlo = c.x() - rb, yhi = c.y() + rb, ylo = c.y() - rb;
        xmax = xhi / (xhi >= 0 ? zn : zf), xmin = xlo / (xlo >= 0 ? zf : zn);
        ymax = yhi / (yhi >= 0 ? zn : zf), ymin = ylo / (ylo >= 0 ? zf : zn);
      } else {
        // tighter: project the 8 corners of the shape's box (all in front of the camera, as c.z - rb > near)
        const Eigen::Matrix3f Rcs = Rc.transpose() * p.R;
        const Eigen::Vector3f h(s.half.x(), s.kind == ShapeKind::Cylinder ? s.half.x() : s.half.y(),
                                s.kind == ShapeKind::Cylinder ? s.half.y() : s.half.z());
        xmin = ymin = std::numeric_limits<float>::infinity();
        xmax = ymax = -xmin;
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3f q = c + Rcs * Eigen::Vector3f((corner & 1) ? h.x() : -h.x(), (corner & 2) ? h.y() : -h.y(),
                                                               (corner & 4) ? h.z() : -h.z());
          const float iz = 1.0f / q.z();
          xmin = std::min(xmin, q.x() * iz), xmax = std::max(xmax, q.x() * iz);
          ymin = std::min(ymin, q.y() * iz), ymax = std::max(ymax, q.y() * iz);
        }
      }
      u0 = std::max(0, static_cast<int>(std::floor(cam.cx + cam.fx * xmin)));
      u1 = std::min(W - 1, static_cast<int>(std::ceil(cam.cx + cam.fx * xmax)));
      v0 = std::max(0, static_cast<int>(std::floor(cam.cy + cam.fy * ymin)));
      v1 = std::min(H - 1, static_cast<int>(std::ceil(cam.cy + cam.fy * ymax)));
      if (u0 > u1 || v0 > v1) continue;
    }
    const Eigen::Vector3f du = p.M.col(0) * ifx;
    const std::uint16_t id = static_cast<std::uint16_t>(k + 1);
    for (int v = v0; v <= v1; ++v) {
      const float b = (static_cast<float>(v) - cam.cy) * ify;
      Eigen::Vector3f d = p.M.col(0) * ((static_cast<float>(u0) - cam.cx) * ifx) + p.M.col(1) * b + p.M.col(2);
      float* zrow = &depth_[static_cast<std::size_t>(v) * W];
      std::uint16_t* irow = &index_[static_cast<std::size_t>(v) * W];
      for (int u = u0; u <= u1; ++u, d += du) {
        const float t = intersect(s.kind, s.half, p.o, d, cam.near_clip);
        if (t < zrow[u]) {
          zrow[u] = t;
          irow[u] = id;
        }
      }
    }
  }

  // Pass 2: shading. The room is the background: the ray leaves the room box through exactly one face.
  const Eigen::Vector3f L = -light.direction.normalized();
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
        const RenderShape& s = *p.shape;
        const Eigen::Vector3f dl = p.M * Eigen::Vector3f(a, b, 1.0f);
        const Eigen::Vector3f pl = p.o + depth_[i] * dl;
        const Eigen::Vector3f n = p.R * localNormal(s.kind, s.half, pl);
        const float diff = std::max(0.0f, n.dot(L));
        const Eigen::Vector3f view = -dw.normalized();
        const Eigen::Vector3f hv = (L + view).normalized();
        float sp = std::max(0.0f, n.dot(hv));
        sp *= sp; sp *= sp; sp *= sp; sp *= sp;  // ^16
        colour = s.colour * (light.ambient + light.intensity * diff) +
                 Eigen::Vector3f::Constant(light.specular * light.intensity * sp * (diff > 0 ? 1.0f : 0.0f)) +
                 s.emissive;
        tag = s.tag;
      } else {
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
        // Walls get half the direct light whatever their side: a room has bounce light, and a black wall behind
        // the robot would make the silhouette trivially easy.
        float shade = light.ambient + light.intensity * (axis == 2 ? std::max(0.0f, n.dot(L)) * 0.8f : 0.45f);
        if (axis == 2 && !upper) {
          colour = room.floor_colour;
          if (room.tile > 0) {
            const int tx = static_cast<int>(std::floor(hit.x() / room.tile)), ty = static_cast<int>(std::floor(hit.y() / room.tile));
            if ((tx + ty) & 1) colour *= 0.92f;
          }
          for (const Eigen::Vector3f& blob : room.blobs) {
            const float dx = hit.x() - blob.x(), dy = hit.y() - blob.y();
            const float f = 1.0f - (dx * dx + dy * dy) / (blob.z() * blob.z());
            if (f > 0) shade *= 1.0f - 0.45f * f;
          }
        } else if (axis == 2) {
          colour = room.ceiling_colour;
        } else {
          colour = room.wall_colour;
          // a skirting board: a darker band at the bottom of every wall
          if (hit.z() < 0.08f) colour *= 0.6f;
        }
        colour *= shade;
      }
      if (sigma > 0) {
        const std::uint32_t h1 = hash32(static_cast<std::uint32_t>(i) * 3u + light.noise_seed * 0x9e3779b9u);
        for (int c = 0; c < 3; ++c) {
          const std::uint32_t h2 = hash32(h1 + static_cast<std::uint32_t>(c) * 0x85ebca6bu);
          const float n2 = (static_cast<float>(h2 & 0xffff) + static_cast<float>(h2 >> 16)) / 65535.0f - 1.0f;
          colour[c] += sigma * n2;
        }
      }
      std::uint8_t* px = target.rgb + 3 * i;
      px[0] = toByte(colour.x());
      px[1] = toByte(colour.y());
      px[2] = toByte(colour.z());
      if (target.tags) target.tags[i] = tag;
    }
  }
}

}  // namespace gesture_learning::sim
