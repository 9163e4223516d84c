// World: the ROS-free simulator core. Two NAOs (demonstrator, learner) face each other in a room; a Bullet
// collision world holds one kinematic collision object per URDF shape (robots are position-controlled like a
// stiff NAO, so they never fall; Bullet reports contacts between them); time advances in fixed steps; each robot
// executes primitives (IK through Cartesian waypoints, base motion), shows LEDs and renders its top camera.
#pragma once

#include "gesture_learning/sim/ik.h"
#include "gesture_learning/sim/primitives.h"
#include "gesture_learning/sim/renderer.h"
#include "gesture_learning/sim/robot_model.h"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace gesture_learning::sim {

enum class LedColour : std::uint8_t { Off = 0, Red = 1, Green = 2, Blue = 3, White = 4 };  // = LedState.msg
Eigen::Vector3f ledRgb(LedColour c);

// The world's settings. Each initializer is the default; key, unit, range and meaning are declared once, in
// simSettings() (src/sim/config.cpp), which every reader and docs/SIMULATOR.md's table go through.
struct SimConfig {
  double distance = 1.0;
  double physics_rate = 120.0;
  double camera_rate = 30.0;
  int image_width = 320, image_height = 240;
  double hfov_deg = 60.9, vfov_deg = 47.6;   // NAO top camera
  double head_pitch = 0.20;
  double start_time = 1.0;            // not 0: ROS time 0 means "unset" to many tools
  std::uint32_t seed = 1;
  bool randomise = false;
  double light_direction_jitter = 0.35;
  double light_intensity_jitter = 0.25;
  double colour_jitter = 0.05;
  double pixel_noise = 3.0;
  double camera_jitter_rotation = 0.004;
  double camera_jitter_translation = 0.002;
  double ik_tolerance = 0.01;
  double tracking_tolerance = 0.02;
  double room_half_size = 2.5;
  double room_height = 2.4;
  std::map<std::string, double> rest_posture;   // joint name -> rad; joints not listed: 0
};

// The posture every primitive starts and ends in: config.rest_posture, HeadPitch at config.head_pitch, 0 elsewhere,
// clamped into the limits; one value per model joint. Throws std::runtime_error for a joint the model lacks.
std::vector<double> restPosture(const SimConfig& config, const RobotModel& model);

struct PrimitiveEventData {
  std::string robot, primitive;
  bool started = true;                // false = ended
  std::uint32_t execution_id = 0, seed = 0;
  bool success = false;
  std::string message;
  double time = 0.0;
};

struct ExecutionStatus {
  bool running = false;
  std::string primitive;
  double progress = 0.0;              // 0..1
  int waypoint = 0;
  std::uint32_t execution_id = 0;
  std::uint32_t seed = 0;
  // of the last finished execution:
  bool finished = false, success = false;
  std::string message;
  double start = 0.0, end = 0.0;
};

struct ImageBox {
  bool visible = false;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;   // inclusive pixel bounds
  int pixels = 0;
};

class World {
 public:
  World(const SimConfig& config, const RobotModel& model, const PrimitiveLibrary& primitives);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  static const std::vector<std::string>& robotNames();   // {"demonstrator", "learner"}
  int robotIndex(const std::string& name) const;         // -1 if unknown

  void step();                         // one physics step (1 / physics_rate)
  double time() const { return time_; }
  std::uint64_t stepCount() const { return steps_; }
  double dt() const { return 1.0 / config_.physics_rate; }
  bool cameraDue() const;              // a camera frame belongs to the step just taken

  // Starts a primitive; returns "" or why not (unknown name, already running, unreachable waypoint).
  std::string startPrimitive(int robot, const std::string& name, std::uint32_t seed, bool perturb);
  std::string checkPrimitive(int robot, const std::string& name) const;   // "" or why the robot or name is unknown
  void cancelPrimitive(int robot, const std::string& why);
  const ExecutionStatus& status(int robot) const { return robots_[static_cast<std::size_t>(robot)].status; }
  std::vector<PrimitiveEventData> takeEvents();

  void setLeds(int robot, LedColour colour, double duration);
  LedColour leds(int robot) const { return robots_[static_cast<std::size_t>(robot)].led; }
  double ledsUntil(int robot) const { return robots_[static_cast<std::size_t>(robot)].led_until; }

  // Renders robot's top camera into rgb (width*height*3); tags (optional) get the shape tag per pixel.
  void renderCamera(int robot, std::uint8_t* rgb, std::uint16_t* tags = nullptr);
  // Both cameras at once (rgb[r] null: robot r's camera is skipped), each on its own core: the same images as
  // renderCamera(0, ...) and renderCamera(1, ...) at this instant. Per frame of the simulator nodelet, so the
  // perception nodelets wait for one render rather than two.
  void renderCameras(const std::array<std::uint8_t*, 2>& rgb, const std::array<std::uint16_t*, 2>& tags = {});
  PinholeCamera camera(int robot) const;        // intrinsics + current optical-frame pose (no jitter)
  // Box of `part` of robot `observed` in a tag image (from renderCamera).
  static ImageBox box(const std::uint16_t* tags, int width, int height, int observed, BodyPart part);
  static std::uint16_t tagOf(int robot, BodyPart part) {
    return static_cast<std::uint16_t>((robot + 1) * 16 + static_cast<int>(part));
  }

  const RobotModel& model() const { return model_; }
  const PrimitiveLibrary& primitives() const { return *primitives_; }
  // Swaps the primitive library (e.g. after the file was edited); running executions keep their own copy.
  void setPrimitives(const PrimitiveLibrary& primitives) { primitives_ = &primitives; }
  const SimConfig& config() const { return config_; }
  const std::vector<double>& jointPositions(int robot) const { return robots_[static_cast<std::size_t>(robot)].q; }
  void setJointTargets(int robot, const std::map<std::string, double>& targets);  // clamped to the limits
  Eigen::Isometry3d startPose(int robot) const { return robots_[static_cast<std::size_t>(robot)].start_pose; }
  // Link pose in the world.
  Eigen::Isometry3d linkPose(int robot, int link) const;
  const std::vector<Eigen::Isometry3d>& linkPoses(int robot) const { return robots_[static_cast<std::size_t>(robot)].poses; }
  Eigen::Vector3d effectorPosition(int robot, const std::string& arm) const;   // torso frame
  const ArmIk& arm(const std::string& arm) const;
  int contacts() const { return contacts_; }   // contact points between the two robots at the last step
  std::vector<double> restPosture() const { return rest_; }

 private:
  struct Execution {
    Primitive primitive;
    double t0 = 0;
    std::vector<double> q_start;                   // joints when it started
    std::map<std::string, Eigen::Vector3d> start_xyz;   // per arm track: effector start (torso frame)
    std::vector<double> q_peak;                    // joint targets at the end of the waypoint phase
    std::vector<std::size_t> next_check;           // per track: next waypoint whose error is checked
    double worst_error = 0;
    bool peak_reached = false;
  };
  struct Robot {
    std::string name;
    Eigen::Isometry3d start_pose;
    std::vector<double> q, q_target;
    std::vector<Eigen::Isometry3d> poses;          // link poses in the world
    LedColour led = LedColour::Off;
    double led_until = 0;                          // 0: until changed
    std::unique_ptr<Execution> exec;
    ExecutionStatus status;
    std::uint32_t executions = 0;
  };
  struct Body;                                     // one Bullet collision object + its material

  // What one camera sees at this instant: the shapes (without its own head), the jittered camera, the lighting.
  struct View {
    std::vector<RenderShape> shapes;
    PinholeCamera camera;
    Lighting light;
  };
  void updateShadows();                             // the robots' blob shadows in room_
  void prepareView(int robot, View& view);
  void renderView(int robot, const View& view, std::uint8_t* rgb, std::uint16_t* tags);
  void updatePoses(Robot& r);
  void control(Robot& r, int index);
  void finish(Robot& r, bool success, const std::string& message);
  std::string checkReachable(const Primitive& p, const std::vector<double>& q0) const;

  SimConfig config_;
  const RobotModel& model_;
  const PrimitiveLibrary* primitives_;
  std::map<std::string, std::unique_ptr<ArmIk>> arms_;
  std::vector<double> rest_;
  std::vector<Robot> robots_;
  double time_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t frames_ = 0;
  int contacts_ = 0;
  std::vector<PrimitiveEventData> events_;
  Room room_;
  Lighting light_;
  Renderer renderers_[2];   // one per camera: each caches its own background
  View views_[2];            // per camera, reused every frame (their shape vectors keep their capacity)
  std::uint32_t jitter_state_ = 0;

  struct Bullet;
  std::unique_ptr<Bullet> bullet_;
  std::vector<std::unique_ptr<Body>> bodies_;
};

}  // namespace gesture_learning::sim
