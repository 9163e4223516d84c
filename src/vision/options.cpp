#include "gesture_learning/vision/options.h"

namespace gesture_learning::vision {

using common::Range;

common::SettingGroup perceptionSettings(PerceptionOptions& o) {
  common::SettingGroup g("perception");
  g.add(o.working_width, {"working_width", "px", Range::atLeast(0),
                          "frames of another width are resized to it (aspect kept); 0 = keep"});
  g.add(o.min_input_size, {"min_input_size", "px", Range::atLeast(1), "smaller images are rejected"});
  g.add(o.subject_faces_camera, {"subject_faces_camera", "", Range::any(),
                                 "left/right are the subject's own sides (its left appears on the image right)"});
  DetectorOptions& d = o.detector;
  g.add(d.type, {"detector/type", "", Range::any(),
                 "hog_svm: the project's trained NAO detector; haar: stock cascades (people)", {"hog_svm", "haar"}});
  g.add(d.hog_svm_file, {"detector/hog_svm_file", "", Range::any(), "detector trained by train_subject_detector"});
  g.add(d.face_cascade, {"detector/face_cascade", "", Range::any(), "haar: cascade XML of the head"});
  g.add(d.upper_body_cascade, {"detector/upper_body_cascade", "", Range::any(),
                               "haar: cascade XML of the torso; \"\" = torso inferred from the head"});
  g.add(d.head_region_top, {"detector/head_region_top", "image height", Range::closed(0, 1),
                            "head search region, top (thesis: upper part of the image)"});
  g.add(d.head_region_bottom, {"detector/head_region_bottom", "image height", Range::closed(0, 1),
                               "head search region, bottom"});
  g.add(d.head_region_left, {"detector/head_region_left", "image width", Range::closed(0, 1),
                             "head search region, left"});
  g.add(d.head_region_right, {"detector/head_region_right", "image width", Range::closed(0, 1),
                              "head search region, right"});
  g.add(d.min_head_fraction, {"detector/min_head_fraction", "image height", Range::openClosed(0, 1),
                              "smallest head height searched; below max_head_fraction"});
  g.add(d.max_head_fraction, {"detector/max_head_fraction", "image height", Range::openClosed(0, 1),
                              "largest head height searched"});
  g.add(d.scale_step, {"detector/scale_step", "", Range::above(1), "ratio between searched head sizes"});
  g.add(d.score_offset, {"detector/score_offset", "decision value", Range::closed(-10, 10),
                         "hog_svm: added to the detector file's thresholds (> 0: fewer, surer hits)"});
  g.add(d.track_margin, {"detector/track_margin", "head heights", Range::atLeast(0),
                         "searched around the last head while tracking"});
  g.add(d.redetect_every, {"detector/redetect_every", "frames", Range::atLeast(0),
                           "between full-image searches while tracking; 0 = only when lost"});
  g.add(d.smoothing, {"detector/smoothing", "", Range::openClosed(0, 1),
                      "weight of the new box in the exponential smoothing of boxes; 1 = none"});
  g.add(d.max_jump, {"detector/max_jump", "head heights", Range::above(0),
                     "a head moving farther in one frame is a false hit"});
  g.add(d.hold_frames, {"detector/hold_frames", "frames", Range::atLeast(0),
                        "the last box is kept this long when the detector misses"});
  g.add(d.torso_width_ratio, {"detector/torso_width_ratio", "head heights", Range::above(0),
                              "torso width (the detector file's measured ratio wins)"});
  g.add(d.torso_height_ratio, {"detector/torso_height_ratio", "head heights", Range::above(0), "torso height"});
  g.add(d.torso_offset_ratio, {"detector/torso_offset_ratio", "head heights", Range::any(),
                               "gap from the head's bottom to the torso's top"});
  g.add(d.hough_min_circles, {"detector/hough_min_circles", "", Range::atLeast(0),
                              "Hough circles a head box must contain (thesis §6.3.1); 0 = off"});
  g.add(d.require_torso, {"detector/require_torso", "", Range::any(),
                          "a new subject needs a detected torso below its head; tracking accepts an inferred one"});
  MotionOptions& m = o.motion;
  g.add(m.history, {"motion/history", "frames", Range::atLeast(1), "MOG2 learning rate after warm-up = 1/history"});
  g.add(m.var_threshold, {"motion/var_threshold", "", Range::above(0),
                          "MOG2 squared Mahalanobis distance of a foreground pixel"});
  g.add(m.mixtures, {"motion/mixtures", "", Range::atLeast(1), "MOG2 Gaussians per pixel"});
  g.add(m.warmup_s, {"motion/warmup_s", "s", Range::atLeast(0),
                     "fast background learning at the start (subject assumed still)"});
  g.add(m.opening_fraction, {"motion/opening_fraction", "image width", Range::closedOpen(0, 0.5),
                             "erosion + dilation kernel of the foreground mask"});
  g.add(m.closing_fraction, {"motion/closing_fraction", "image width", Range::closedOpen(0, 0.5),
                             "dilation + erosion that closes holes in limbs; 0 = off"});
  g.add(m.colour, {"motion/colour", "", Range::any(), "MOG2 on colour (true) or grey (false, about 3x cheaper)"});
  g.add(m.background_refresh, {"motion/background_refresh", "frames", Range::atLeast(1),
                               "between read-outs of the background image for the ghost test"});
  g.add(m.energy_opening, {"motion/energy_opening", "head heights", Range::atLeast(0),
                           "extra opening of the mask the motion energy counts (jitter flicker is thin); 0 = off"});
  g.add(m.jitter_shift, {"motion/jitter_shift", "image width", Range::closedOpen(0, 0.05),
                         "foreground the background this far away explains is camera jitter (segmentation only); "
                         "0 = off"});
  g.add(m.jitter_tolerance, {"motion/jitter_tolerance", "grey levels", Range::closed(0, 255),
                             "that explanation widened by this much"});
  g.add(m.camera_motion_fraction, {"motion/camera_motion_fraction", "image", Range::openClosed(0, 1),
                                   "more foreground than this: the camera moved, the background starts over"});
  g.add(m.stabilise_max_shift, {"motion/stabilise_max_shift", "image width", Range::closedOpen(0, 0.5),
                                "frames registered to the background's view up to this shift; 0 = off "
                                "(experimental)"});
  g.add(m.stabilise_scale, {"motion/stabilise_scale", "image size", Range::openClosed(0, 1),
                            "the registration works on the grey frame reduced to this"});
  g.add(m.stabilise_body_margin, {"motion/stabilise_body_margin", "head heights", Range::atLeast(0),
                                  "around the observed head and torso, left out of the registration"});
  g.add(m.own_robot, {"motion/own_robot", "", Range::any(),
                      "the robot whose camera this is: its own primitives freeze the background; \"\" = unknown"});
  LimbOptions& l = o.limbs;
  g.add(l.min_area, {"limbs/min_area", "head areas", Range::atLeast(0), "smallest limb region"});
  g.add(l.touch_margin, {"limbs/touch_margin", "head heights", Range::atLeast(0),
                         "a limb touches the torso box grown by this"});
  g.add(l.max_below_torso, {"limbs/max_below_torso", "head heights", Range::any(),
                            "limbs end at most this far below the torso bottom (legs are not limbs)"});
  g.add(l.max_reach, {"limbs/max_reach", "head heights", Range::above(0), "limbs lie within this of the torso box"});
  g.add(l.shoulder_drop, {"limbs/shoulder_drop", "torso height", Range::closed(0, 1),
                          "shoulder below the torso top"});
  g.add(l.elbow_min_depth, {"limbs/elbow_min_depth", "head heights", Range::atLeast(0),
                            "a convexity defect this deep between shoulder and hand is the elbow"});
  g.add(l.detail_zone, {"limbs/detail_zone", "limb length", Range::closed(0, 1),
                        "details lie within this of the hand tip"});
  g.add(l.detail_min_depth, {"limbs/detail_min_depth", "head heights", Range::atLeast(0),
                             "finger-like defects are at least this deep"});
  g.add(l.detail_max_depth, {"limbs/detail_max_depth", "head heights", Range::atLeast(0), "and at most this deep"});
  g.add(l.max_details, {"limbs/max_details", "", Range::atLeast(0), "details per hand"});
  g.add(l.ghost_window, {"limbs/ghost_window", "head heights", Range::above(0),
                         "half size of the edge window of the ghost test"});
  g.add(l.ghost_ratio, {"limbs/ghost_ratio", "", Range::atLeast(0),
                        "a hand tip is real if current edges >= ratio * background edges around it"});
  SegmenterOptions& s = o.segmenter;
  g.add(s.mode, {"segmenter/mode", "", Range::any(),
                 "motion; oracle = the simulator's PrimitiveEvents (ablation only)", {"motion", "oracle"}});
  g.add(s.oracle_robot, {"segmenter/oracle_robot", "", Range::any(), "oracle: the robot whose primitives count; "
                                                                     "\"\" = any"});
  g.add(s.start_threshold, {"segmenter/start_threshold", "subject region", Range::closed(0, 1),
                            "motion energy (moving fraction) that starts a gesture"});
  g.add(s.stop_threshold, {"segmenter/stop_threshold", "subject region", Range::closed(0, 1),
                           "motion energy below which the subject is still (hysteresis, <= start_threshold)"});
  g.add(s.energy_window_s, {"segmenter/energy_window_s", "s", Range::atLeast(0),
                            "the motion energy is summarised over this window"});
  g.add(s.energy_statistic, {"segmenter/energy_statistic", "", Range::any(),
                             "of the window; the median ignores flicker bursts shorter than half the window",
                             {"median", "mean"}});
  g.add(s.min_gesture_s, {"segmenter/min_gesture_s", "s", Range::atLeast(0), "shorter motions are not gestures"});
  g.add(s.min_pause_s, {"segmenter/min_pause_s", "s", Range::atLeast(0), "stillness that ends a gesture"});
  g.add(s.max_gesture_s, {"segmenter/max_gesture_s", "s", Range::above(0),
                          "a segment is closed after this long in any case"});
  FeedbackLightOptions& c = o.light;
  g.add(c.min_saturation, {"feedback_light/min_saturation", "", Range::closed(0, 255),
                           "HSV saturation of a lit LED pixel"});
  g.add(c.min_value, {"feedback_light/min_value", "", Range::closed(0, 255), "HSV value of a lit LED pixel"});
  g.add(c.red_hue_max, {"feedback_light/red_hue_max", "OpenCV hue", Range::closed(0, 180),
                        "red: hue <= this or >= red_hue_min_wrap"});
  g.add(c.red_hue_min_wrap, {"feedback_light/red_hue_min_wrap", "OpenCV hue", Range::closed(0, 180),
                             "red: hue >= this or <= red_hue_max"});
  g.add(c.green_hue_min, {"feedback_light/green_hue_min", "OpenCV hue", Range::closed(0, 180), "green hue range, low"});
  g.add(c.green_hue_max, {"feedback_light/green_hue_max", "OpenCV hue", Range::closed(0, 180),
                          "green hue range, high"});
  g.add(c.min_lit_fraction, {"feedback_light/min_lit_fraction", "searched pixels", Range::openClosed(0, 1),
                             "lit fraction below this: OFF"});
  g.add(c.full_lit_fraction, {"feedback_light/full_lit_fraction", "searched pixels", Range::openClosed(0, 1),
                              "lit fraction at which the confidence saturates"});
  g.add(c.region_margin, {"feedback_light/region_margin", "head heights", Range::atLeast(0),
                          "searched region = head and torso boxes grown by this"});
  // What people tune on a new camera while watching the debug image (rqt_reconfigure): the segmenter's thresholds
  // and windows, the LED colour thresholds and the detector's score and tracking. Perception::retune applies them
  // between two frames without losing the stages' state; everything else needs a restart (files, modes, models
  // whose state depends on the setting).
  g.markLive({"segmenter/start_threshold", "segmenter/stop_threshold", "segmenter/energy_window_s",
              "segmenter/min_gesture_s", "segmenter/min_pause_s", "segmenter/max_gesture_s",
              "feedback_light/min_saturation", "feedback_light/min_value", "feedback_light/red_hue_max",
              "feedback_light/red_hue_min_wrap", "feedback_light/green_hue_min", "feedback_light/green_hue_max",
              "feedback_light/min_lit_fraction", "feedback_light/full_lit_fraction", "feedback_light/region_margin",
              "detector/score_offset", "detector/min_head_fraction", "detector/max_head_fraction",
              "detector/max_jump", "detector/hold_frames", "detector/smoothing"});
  return g;
}

void validate(const PerceptionOptions& o) {
  const std::string source = "perception options";
  PerceptionOptions copy = o;
  perceptionSettings(copy).validate(source);
  // Rules between keys, which no single declaration can state.
  auto require = [&](bool ok, const char* key, const char* why) {
    if (!ok) throw common::SettingError(source + ": key '" + key + "' " + why);
  };
  require(o.detector.min_head_fraction < o.detector.max_head_fraction, "detector/min_head_fraction",
          "must be < detector/max_head_fraction");
  require(o.detector.head_region_top < o.detector.head_region_bottom, "detector/head_region_top",
          "must be < head_region_bottom");
  require(o.detector.head_region_left < o.detector.head_region_right, "detector/head_region_left",
          "must be < head_region_right");
  require(o.segmenter.stop_threshold <= o.segmenter.start_threshold, "segmenter/stop_threshold",
          "must be <= start_threshold (hysteresis)");
  require(o.light.full_lit_fraction >= o.light.min_lit_fraction, "feedback_light/min_lit_fraction",
          "must be <= full_lit_fraction");
}

PerceptionOptions loadOptionsFile(const std::string& path) {
  PerceptionOptions o;
  common::SettingGroup g = perceptionSettings(o);
  common::readSettingsFile(path, g);
  try {
    validate(o);
  } catch (const common::SettingError& e) {
    throw common::SettingError(path + ": " + e.what());
  }
  return o;
}

}  // namespace gesture_learning::vision
