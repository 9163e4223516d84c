// Renderer: a small software ray caster for scenes made of boxes, spheres and cylinders (what the NAO model and
// the Bullet collision world consist of), plus an axis-aligned room (floor, walls, ceiling).
//
// Why our own and not Bullet's rayTest: 320x240 = 76,800 rays per frame; Bullet's world ray test costs 12-16 ms
// for a quarter of that (docs/anchors.md §3) and its default convex cast gives wrong silhouettes. Here each shape
// is intersected analytically, only over the pixels of its projected bounding sphere (screen-space culling), with
// a depth buffer; a second pass shades the winners (Lambert + a little Blinn specular, LEDs emissive).
// Single-threaded on purpose: one core per camera.
#pragma once

#include "gesture_learning/sim/robot_model.h"

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace gesture_learning::sim {

struct RenderShape {
  ShapeKind kind = ShapeKind::Box;
  Eigen::Vector3f half{0.1f, 0.1f, 0.1f};  // box: half extents; sphere: (r, -, -); cylinder: (r, half length, -)
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();  // shape frame in the world
  Eigen::Vector3f colour{1, 1, 1};      // albedo, linear 0..1
  Eigen::Vector3f emissive{0, 0, 0};    // added after lighting (LEDs)
  std::uint16_t tag = 0;                // written to the tag buffer where this shape is visible (0 = room)
};

struct Room {
  Eigen::Vector3f min{-3.0f, -3.0f, 0.0f}, max{3.0f, 3.0f, 2.5f};
  Eigen::Vector3f floor_colour{0.62f, 0.55f, 0.45f}, wall_colour{0.78f, 0.80f, 0.82f}, ceiling_colour{0.9f, 0.9f, 0.9f};
  float tile = 0.5f;                    // floor tile size (m); 0 = plain floor
  // Soft blob shadows on the floor, one per robot (centre x, y, radius m): cheap grounding cue.
  std::vector<Eigen::Vector3f> blobs;
};

struct PinholeCamera {
  int width = 320, height = 240;
  float fx = 272.1f, fy = 272.0f, cx = 159.5f, cy = 119.5f;
  // Optical frame in the world: z forward, x right, y down (REP 103 camera convention).
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  float near_clip = 0.02f;  // m, along z
  // From horizontal and vertical field of view (rad) and the image size.
  static PinholeCamera fromFov(int width, int height, double hfov, double vfov);
};

struct Lighting {
  Eigen::Vector3f direction{-0.3f, 0.2f, -1.0f};  // direction the light travels (world), normalised on use
  float intensity = 0.85f;
  float ambient = 0.35f;
  float specular = 0.25f;
  float noise_sigma = 0.0f;   // per-pixel noise, in 0..255 grey levels (triangular distribution of that std)
  std::uint32_t noise_seed = 0;
};

struct RenderTarget {
  int width = 0, height = 0;
  std::uint8_t* rgb = nullptr;        // width*height*3, row-major, tightly packed (step = 3*width)
  std::uint16_t* tags = nullptr;      // optional: width*height shape tags (0 = room / nothing)
};

class Renderer {
 public:
  // Renders shapes + room seen by camera into target (sizes must match the camera).
  void render(const std::vector<RenderShape>& shapes, const Room& room, const PinholeCamera& camera,
              const Lighting& light, RenderTarget target);

 private:
  struct Background {
    Eigen::Vector3f colour;
    float shade = 0, x = 0, y = 0;   // light factor; floor hit point (for the blob shadows)
    bool floor = false;
  };
  struct Prepared;   // one shape's ray transform for the frame being rendered (renderer.cpp)
  struct PixelRect {
    int u0, u1, v0, v1;   // inclusive pixel bounds
  };
  // Pass 1: depth test of every shape over the pixels it can cover; fills depth_ and index_.
  std::vector<Prepared> depthPass(const std::vector<RenderShape>& shapes, const PinholeCamera& camera);
  // Where a shape (rotation R) can appear in the image; false when it is culled.
  static bool screenRect(const RenderShape& shape, const Eigen::Matrix3f& R, const PinholeCamera& camera,
                         PixelRect& rect);
  void rasterise(const Prepared& p, std::uint16_t id, const PixelRect& rect, const PinholeCamera& camera);
  bool backgroundCached(const Room& room, const PinholeCamera& camera, const Lighting& light) const;
  void cacheBackground(const Room& room, const PinholeCamera& camera, const Lighting& light, const Eigen::Vector3f& L);
  void computeBackground(std::size_t i, const Eigen::Vector3f& dw, const Eigen::Vector3f& oc, const Room& room,
                         const Eigen::Vector3f& L, const Lighting& light);
  // Pass 2: the colour (and tag) of every pixel from the depth pass's winners or the cached room.
  void shade(const std::vector<Prepared>& prepared, const Room& room, const PinholeCamera& camera,
             const Lighting& light, const Eigen::Vector3f& L, RenderTarget target) const;
  // Per pixel, so inline: defined in renderer.cpp, the only place that calls them.
  static inline Eigen::Vector3f shadeSurface(const Prepared& p, float a, float b, const Eigen::Vector3f& dw, float t,
                                             const Eigen::Vector3f& L, const Lighting& light);
  static inline Eigen::Vector3f shadeRoom(const Background& bg, const Room& room);

  std::vector<Background> background_;   // the room per pixel, valid for the camera/room/light below
  Eigen::Matrix4f bg_pose_ = Eigen::Matrix4f::Zero();
  float bg_fx_ = 0, bg_fy_ = 0, bg_cx_ = 0, bg_cy_ = 0, bg_tile_ = 0, bg_ambient_ = 0;
  Eigen::Vector3f bg_room_min_, bg_room_max_, bg_floor_, bg_wall_, bg_ceiling_;
  Eigen::Vector4f bg_light_ = Eigen::Vector4f::Zero();
  std::vector<float> depth_;
  std::vector<std::uint16_t> index_;   // shape index + 1 per pixel, 0 = room
  std::vector<std::uint16_t> tags_;
};

}  // namespace gesture_learning::sim
