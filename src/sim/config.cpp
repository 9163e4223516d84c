#include "gesture_learning/sim/config.h"

#include <stdexcept>

namespace gesture_learning::sim {

using common::Range;

common::SettingGroup simSettings(SimSettings& s) {
  // Ranges are checked before anything is sized or stepped by them: images up to 4096 px, rates up to 10 kHz.
  common::SettingGroup g("simulator");
  SimConfig& c = s.world;
  g.add(c.distance, {"distance", "m", Range::openClosed(0.2, 20), "between the two robots' torsos at the start"});
  g.add(c.physics_rate, {"physics_rate", "Hz", Range::closed(1, 10000),
                         "fixed simulation step: joint control, IK, Bullet collision detection"});
  g.add(c.camera_rate, {"camera_rate", "Hz", Range::closed(0.1, 1000),
                        "both top cameras, in simulated time; at most physics_rate"});
  g.add(c.image_width, {"image_width", "px", Range::closed(16, 4096), "camera image width (NAO's kQVGA: 320)"});
  g.add(c.image_height, {"image_height", "px", Range::closed(16, 4096), "camera image height"});
  g.add(c.hfov_deg, {"hfov_deg", "deg", Range::closed(1, 179), "horizontal field of view (NAO top camera)"});
  g.add(c.vfov_deg, {"vfov_deg", "deg", Range::closed(1, 179), "vertical field of view"});
  g.add(c.head_pitch, {"head_pitch", "rad", Range::closed(-1.6, 1.6),
                       "both robots look this much down, so the other robot fills the view"});
  g.add(c.start_time, {"start_time", "s", Range::closed(0, 1e9), "simulated clock at the start"});
  g.add(c.seed, {"seed", "", Range::closed(0, 4294967295.0),
                 "seed of the domain randomisation (lighting, colours, noise, jitter)"});
  g.add(c.randomise, {"randomise", "", Range::any(), "domain randomisation on/off"});
  g.add(c.light_direction_jitter, {"light_direction_jitter", "rad", Range::closed(0, 3.2),
                                   "max rotation of the light direction (randomise only)"});
  g.add(c.light_intensity_jitter, {"light_intensity_jitter", "", Range::closed(0, 1),
                                   "max relative change of the light intensity (randomise only)"});
  g.add(c.colour_jitter, {"colour_jitter", "", Range::closed(0, 1),
                          "max relative change per colour channel per shape (randomise only)"});
  g.add(c.pixel_noise, {"pixel_noise", "grey levels", Range::closed(0, 128), "pixel noise std (randomise only)"});
  g.add(c.camera_jitter_rotation, {"camera_jitter_rotation", "rad", Range::closed(0, 0.5),
                                   "camera orientation jitter std per frame (randomise only)"});
  g.add(c.camera_jitter_translation, {"camera_jitter_translation", "m", Range::closed(0, 0.5),
                                      "camera position jitter std per frame (randomise only)"});
  g.add(c.ik_tolerance, {"ik_tolerance", "m", Range::closed(1e-6, 1),
                         "IK error above which a waypoint counts as unreachable"});
  g.add(c.tracking_tolerance, {"tracking_tolerance", "m", Range::closed(1e-6, 1),
                               "effector error at a waypoint's time that still counts as reached"});
  g.add(c.room_half_size, {"room_half_size", "m", Range::closed(0.5, 100),
                           "the room is a square of twice this side; more than half the distance"});
  g.add(c.room_height, {"room_height", "m", Range::closed(0.7, 100), "room height"});
  g.add(c.rest_posture, {"rest_posture", "rad", Range::closed(-6.3, 6.3),
                         "joint name: angle of the pose every primitive starts and ends in; joints not listed: 0"});
  SimNodeletOptions& n = s.nodelet;
  g.add(n.real_time_factor, {"real_time_factor", "", Range::atLeast(0),
                             "nodelet only: simulated s per wall s; 0 = as fast as possible"});
  g.add(n.render_unsubscribed, {"render_unsubscribed", "", Range::any(),
                                "nodelet only: render a camera nobody subscribes to"});
  g.add(n.start_when_watched, {"start_when_watched", "", Range::any(),
                               "nodelet only: simulated time stays at start_time until both cameras have a "
                               "subscriber, so a run's timeline does not depend on how long start-up took"});
  g.add(n.wait_for_consumers, {"wait_for_consumers", "", Range::any(),
                               "nodelet only: lockstep; a frame is published once the in-process image consumers "
                               "are done with the last one, so load slows the simulation, never drops frames"});
  g.add(n.pipelined, {"pipelined", "", Range::any(),
                      "nodelet only, with wait_for_consumers: render frame k+1 while the consumers process frame k "
                      "(one frame of latency, as a real camera has)"});
  g.add(n.consumer_timeout, {"consumer_timeout", "s wall", Range::openClosed(0, 3600),
                             "nodelet only: longest wait for one consumer and frame before the simulator moves on"});
  g.add(n.hold_for_decisions, {"hold_for_decisions", "", Range::any(),
                               "nodelet only: the decision barrier (docs/SIMULATOR.md, Decisions): the clock stops "
                               "before a step while a decision due by then is pending, and stays at start_time until "
                               "the decision 'start' is answered, so the closed loop's nodes act at simulated times "
                               "that do not depend on the machine's load"});
  g.add(n.decision_timeout_s, {"decision_timeout_s", "s wall", Range::openClosed(0, 86400),
                               "nodelet only, with hold_for_decisions: longest wait for one pending decision; then "
                               "it is dropped with a warning (its node died or hangs; the run is no longer "
                               "repeatable)"});
  g.add(n.urdf_file, {"urdf_file", "", Range::any(),
                      "nodelet only: the robot model; \"\" = the package's urdf/nao.urdf"});
  g.add(n.primitives_file, {"primitives_file", "", Range::any(),
                            "nodelet only: the primitives, re-read when edited; \"\" = the package's "
                            "config/primitives.yaml"});
  return g;
}

namespace {

// Rules between keys, which no single declaration can state.
void checkRelations(const SimConfig& c, const std::string& source) {
  if (c.camera_rate > c.physics_rate)
    throw common::SettingError(source + ": key 'camera_rate' must be <= physics_rate");
  if (!(c.room_half_size > c.distance / 2))
    throw common::SettingError(source + ": key 'room_half_size' must be larger than half the distance");
}

SimSettings settingsFromYaml(const std::string& text, const std::string& source) {
  SimSettings s;
  common::SettingGroup g = simSettings(s);
  common::readSettingsYaml(text, source, g);
  checkRelations(s.world, source);
  return s;
}

}  // namespace

SimSettings loadSimSettings(const std::string& path) {
  SimSettings s;
  common::SettingGroup g = simSettings(s);
  common::readSettingsFile(path, g);
  checkRelations(s.world, path);
  return s;
}

SimConfig loadSimConfig(const std::string& path) { return loadSimSettings(path).world; }

SimConfig simConfigFromYaml(const std::string& text, const std::string& src) {
  return settingsFromYaml(text, src).world;
}

void validateSimConfig(const SimConfig& c, const std::string& source) {
  SimSettings s{c, {}};
  simSettings(s).validate(source);
  checkRelations(c, source);
}

}  // namespace gesture_learning::sim
