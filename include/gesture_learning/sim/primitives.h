// Primitives as data: every gesture and reaction is a list of tracks (an arm's effector waypoints in the torso
// frame, or the base's planar motion), with times, read from config/primitives.yaml. A user adds a gesture by
// editing that file; nothing is compiled in.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace gesture_learning::sim {

struct Waypoint {
  double t = 0.0;                 // s after the primitive starts
  Eigen::Vector3d value{0, 0, 0}; // arm: x, y, z (m, torso frame); base: x, y (m), yaw (rad), start frame
};

struct Track {
  std::string effector;           // "LArm", "RArm" or "base"
  bool relative = true;           // arm: offsets from the effector position at the start (thesis/NAOqi style)
  std::vector<Waypoint> waypoints;
  bool isBase() const { return effector == "base"; }
  // The track's value tau s after the start, the path the simulator follows and the exported trajectory samples:
  // from `origin` at 0 through the waypoints, easing in and out between them (smoothstep), holding the last.
  // origin: zero for relative and base tracks (offsets from the start), the effector's start for absolute ones.
  Eigen::Vector3d valueAt(double tau, const Eigen::Vector3d& origin) const;
};

// 3s^2 - 2s^3 on s clamped to [0, 1]: zero velocity at both ends, so the motion stops at every waypoint.
double smoothstep(double s);

// The longest a primitive's waypoint time or return may be (s, after time_scale): shipped primitives last at
// most 4 s and the fault tests use up to 1000 s; a file that says 1e9 would keep the robot busy for ever.
constexpr double kMaxPrimitiveSeconds = 3600.0;

struct Primitive {
  std::string name;
  std::string role;               // "gesture" or "reaction"
  std::string description;
  std::vector<Track> tracks;
  double return_time = 1.0;       // s to go back to the rest posture and the start pose after the last waypoint
  double peakTime() const;        // time of the last waypoint (the gesture is fully shown)
  double duration() const { return peakTime() + return_time; }
};

class PrimitiveLibrary {
 public:
  // Throw std::runtime_error naming the file, the primitive and the field at fault.
  static PrimitiveLibrary fromFile(const std::string& path);
  static PrimitiveLibrary fromYaml(const std::string& text, const std::string& source_name = "<string>");

  const Primitive* find(const std::string& name) const;   // nullptr if unknown
  std::vector<std::string> names(const std::string& role = "") const;
  double perturbation() const { return perturbation_; }

  // Thesis App. A: every arm waypoint coordinate moved by uniform(-p, p), independently, from a seed.
  // The same (primitive, seed) always gives the same waypoints.
  Primitive perturbed(const Primitive& p, std::uint32_t seed) const;

 private:
  std::map<std::string, Primitive> primitives_;
  double perturbation_ = 0.02;
};

// The primitives file as a live source: edits are picked up at the next refresh(), so a user can add or change a
// gesture while the simulator runs. A malformed edit is reported and the previous primitives stay in use.
class PrimitiveFile {
 public:
  explicit PrimitiveFile(std::string path);   // throws std::runtime_error if the file is bad at start
  // Reloads the file if its modification time or size changed. Returns "" or the error (library unchanged).
  std::string refresh();
  const PrimitiveLibrary& library() const { return *library_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<PrimitiveLibrary> library_;
  std::int64_t stamp_ = 0;
  std::uintmax_t size_ = 0;
};

// Deterministic uniform [0,1) from a 32-bit Mersenne twister output (std:: distributions differ between
// standard libraries; this does not).
double unitUniform(std::uint32_t bits);

}  // namespace gesture_learning::sim
