// Options of every perception stage as plain structs (as cartographer's node options): filled from
// config/perception.yaml by the nodelet (ROS params) or the video tool (yaml-cpp), passed down, never read from a
// global. visitOptions() is the one list of keys, so both readers stay in step with the structs.
// Sizes are relative to the image or to the detected head height, never fixed pixels, so the same config works
// at any resolution and distance.
#pragma once

#include <string>

namespace gesture_learning::vision {

struct DetectorOptions {
  std::string type = "hog_svm";   // "hog_svm" (the project's trained NAO detector) or "haar" (people)
  std::string hog_svm_file;       // detector file written by train_subject_detector (empty: none)
  std::string face_cascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
  std::string upper_body_cascade; // empty: torso inferred from the head box (the stock cascade is slow and weak)
  // Search region of the head, as fractions of the image (thesis: "upper part for the head").
  double head_region_top = 0.0, head_region_bottom = 0.8, head_region_left = 0.0, head_region_right = 1.0;
  double min_head_fraction = 0.06;  // smallest head height searched, fraction of image height
  double max_head_fraction = 0.35;  // largest head height searched, fraction of image height
  double scale_step = 1.12;         // ratio between searched head sizes
  double track_margin = 1.0;        // search around the last head: +-margin head sizes
  int redetect_every = 30;          // frames between full-image searches while tracking (0 = never)
  double smoothing = 0.5;           // weight of the new box in the exponential smoothing of boxes (1 = none)
  double max_jump = 1.5;            // a head moving more than this many head sizes in one frame is a false hit
  int hold_frames = 5;              // frames the last box is kept when the detector misses
  // Torso expected below the head (head heights): used to search it, or to infer it when no torso detector exists.
  double torso_width_ratio = 1.6, torso_height_ratio = 2.0, torso_offset_ratio = 0.1;
  // Hough-circle verification (thesis §6.3.1): a box must contain at least this many circles (0 = off).
  int hough_min_circles = 0;
  // A subject is acquired (first frame, after losing it) only with a torso detected below the head (thesis: a
  // robot sees both head and torso of the other); tracking then accepts an inferred torso.
  bool require_torso = true;
};

struct MotionOptions {
  int history = 500;              // frames; MOG2 learning rate after warm-up is 1/history
  double var_threshold = 16.0;    // MOG2 squared Mahalanobis distance
  int mixtures = 3;
  double warmup_s = 1.0;          // seconds of fast background learning at the start (subject assumed idle)
  double opening_fraction = 0.01; // erosion/dilation kernel as a fraction of image width (3 px at 320)
  double closing_fraction = 0.015; // dilation/erosion that closes holes in limbs (0 = off); 5 px at 320
  bool colour = true;             // MOG2 on colour (true) or grey (false, about 3x cheaper)
  int background_refresh = 10;    // frames between read-outs of the background image for the ghost test
  double energy_opening = 0.2;    // extra opening of the mask the motion energy counts, head heights (0 = off):
                                  // flicker at edges from camera jitter is thin, a moving limb is not
  // Camera jitter, cheaply: a foreground pixel of the energy mask whose colour lies, in every channel, within the
  // range of the background up to jitter_shift away (fraction of the image width, at least 1 px; 0 = off), widened
  // by jitter_tolerance levels, is the view shaking, not the subject moving. Only the motion energy (segmentation)
  // uses it.
  double jitter_shift = 0.003;     // 1 px at 320
  int jitter_tolerance = 0;
  double camera_motion_fraction = 0.35;  // when this much of the whole image is foreground, the camera itself
                                         // moved (the robot stepped or turned): the background starts over
  // Camera jitter: each frame is registered to the background's view (a shift, by phase correlation) before the
  // background subtraction; a shift beyond this fraction of the image width is not jitter and is not corrected
  // (0 = off).
  double stabilise_max_shift = 0.0;  // experimental, off by default (docs/PERCEPTION.md)
  double stabilise_scale = 0.25;  // the registration works on the grey frame reduced to this fraction
  double stabilise_body_margin = 1.0;  // head heights around the observed head and torso left out of registration
  // The robot whose camera this is ("" = unknown). While it executes a primitive of its own (its PrimitiveEvents:
  // what it knows of its own motor commands, not ground truth about the other robot), the background model is
  // frozen: its own arms crossing its view, or its camera moving with it, must not be learnt into the background,
  // nor restart it; its primitives end at their start pose, where the frozen background fits again.
  std::string own_robot;
};

struct LimbOptions {
  double min_area = 0.15;         // smallest limb region, head areas
  double touch_margin = 0.35;     // a limb must touch the torso box grown by this many head heights
  double max_below_torso = 0.5;   // limbs end at most this far below the torso bottom (legs are not limbs)
  double max_reach = 4.0;         // limbs lie within this many head heights of the torso box
  double shoulder_drop = 0.1;     // shoulder below the torso top, fraction of torso height
  double elbow_min_depth = 0.12;  // a convexity defect this deep (head heights) between shoulder and hand = elbow
  double detail_zone = 0.4;       // details lie within this fraction of the limb length from the hand tip
  double detail_min_depth = 0.08, detail_max_depth = 0.6;  // finger-like defects, head heights
  int max_details = 5;
  double ghost_window = 0.12;     // half size of the edge test window, head heights
  double ghost_ratio = 1.0;       // a tip is real if current edges >= ratio * background edges around it
};

struct SegmenterOptions {
  std::string mode = "motion";    // "motion" or "oracle" (ground-truth PrimitiveEvents, ablation only)
  std::string oracle_robot;       // oracle: the robot whose primitives count (empty: any)
  double start_threshold = 0.02;  // motion energy that starts a gesture (fraction of the subject region)
  double stop_threshold = 0.010;  // motion energy below which the subject is still (hysteresis)
  double energy_window_s = 0.3;   // motion energy is summarised over this window (camera jitter flickers edges)
  // "median" or "mean" of the window. The median ignores flicker bursts shorter than half the window, which the
  // mean turns into a level that keeps a finished gesture open; it lags an abrupt start or stop by half the window.
  std::string energy_statistic = "median";
  double min_gesture_s = 0.4;     // shorter motions are not gestures
  // Stillness that ends a gesture. Short, because the energy is background-subtraction foreground: a pose held
  // mid-gesture stays foreground (it differs from the learnt rest pose), so only the return to rest reads as still.
  double min_pause_s = 0.03;  // one frame at 30 Hz: the window median already says the last 0.15 s were still
  double max_gesture_s = 20.0;    // a segment is closed after this long in any case
};

struct FeedbackLightOptions {
  double min_saturation = 120, min_value = 110;  // HSV (0..255) of a lit LED pixel
  double red_hue_max = 10, red_hue_min_wrap = 170;  // red: hue <= max or >= min_wrap (OpenCV hue 0..180)
  double green_hue_min = 45, green_hue_max = 85;
  double min_lit_fraction = 0.004;  // lit pixels / searched pixels below this: OFF
  double full_lit_fraction = 0.02;  // lit fraction at which confidence saturates
  double region_margin = 0.2;       // searched region = head and torso boxes grown by this many head heights
};

struct PerceptionOptions {
  int working_width = 320;        // frames of another width are resized to this (aspect kept)
  int min_input_size = 32;        // smaller images are rejected
  bool subject_faces_camera = true;  // left/right are the subject's own sides (a facing robot's left is image right)
  DetectorOptions detector;
  MotionOptions motion;
  LimbOptions limbs;
  SegmenterOptions segmenter;
  FeedbackLightOptions light;
};

// Calls f(key, field) for every option; key is "section/name" as in config/perception.yaml.
template <class F>
void visitOptions(PerceptionOptions& o, F&& f) {
  f("working_width", o.working_width);
  f("min_input_size", o.min_input_size);
  f("subject_faces_camera", o.subject_faces_camera);
  auto& d = o.detector;
  f("detector/type", d.type);
  f("detector/hog_svm_file", d.hog_svm_file);
  f("detector/face_cascade", d.face_cascade);
  f("detector/upper_body_cascade", d.upper_body_cascade);
  f("detector/head_region_top", d.head_region_top);
  f("detector/head_region_bottom", d.head_region_bottom);
  f("detector/head_region_left", d.head_region_left);
  f("detector/head_region_right", d.head_region_right);
  f("detector/min_head_fraction", d.min_head_fraction);
  f("detector/max_head_fraction", d.max_head_fraction);
  f("detector/scale_step", d.scale_step);
  f("detector/track_margin", d.track_margin);
  f("detector/redetect_every", d.redetect_every);
  f("detector/smoothing", d.smoothing);
  f("detector/max_jump", d.max_jump);
  f("detector/hold_frames", d.hold_frames);
  f("detector/torso_width_ratio", d.torso_width_ratio);
  f("detector/torso_height_ratio", d.torso_height_ratio);
  f("detector/torso_offset_ratio", d.torso_offset_ratio);
  f("detector/hough_min_circles", d.hough_min_circles);
  f("detector/require_torso", d.require_torso);
  auto& m = o.motion;
  f("motion/history", m.history);
  f("motion/var_threshold", m.var_threshold);
  f("motion/mixtures", m.mixtures);
  f("motion/warmup_s", m.warmup_s);
  f("motion/opening_fraction", m.opening_fraction);
  f("motion/closing_fraction", m.closing_fraction);
  f("motion/colour", m.colour);
  f("motion/background_refresh", m.background_refresh);
  f("motion/energy_opening", m.energy_opening);
  f("motion/jitter_shift", m.jitter_shift);
  f("motion/jitter_tolerance", m.jitter_tolerance);
  f("motion/camera_motion_fraction", m.camera_motion_fraction);
  f("motion/stabilise_max_shift", m.stabilise_max_shift);
  f("motion/stabilise_scale", m.stabilise_scale);
  f("motion/stabilise_body_margin", m.stabilise_body_margin);
  f("motion/own_robot", m.own_robot);
  auto& l = o.limbs;
  f("limbs/min_area", l.min_area);
  f("limbs/touch_margin", l.touch_margin);
  f("limbs/max_below_torso", l.max_below_torso);
  f("limbs/max_reach", l.max_reach);
  f("limbs/shoulder_drop", l.shoulder_drop);
  f("limbs/elbow_min_depth", l.elbow_min_depth);
  f("limbs/detail_zone", l.detail_zone);
  f("limbs/detail_min_depth", l.detail_min_depth);
  f("limbs/detail_max_depth", l.detail_max_depth);
  f("limbs/max_details", l.max_details);
  f("limbs/ghost_window", l.ghost_window);
  f("limbs/ghost_ratio", l.ghost_ratio);
  auto& s = o.segmenter;
  f("segmenter/mode", s.mode);
  f("segmenter/oracle_robot", s.oracle_robot);
  f("segmenter/start_threshold", s.start_threshold);
  f("segmenter/stop_threshold", s.stop_threshold);
  f("segmenter/energy_window_s", s.energy_window_s);
  f("segmenter/energy_statistic", s.energy_statistic);
  f("segmenter/min_gesture_s", s.min_gesture_s);
  f("segmenter/min_pause_s", s.min_pause_s);
  f("segmenter/max_gesture_s", s.max_gesture_s);
  auto& c = o.light;
  f("feedback_light/min_saturation", c.min_saturation);
  f("feedback_light/min_value", c.min_value);
  f("feedback_light/red_hue_max", c.red_hue_max);
  f("feedback_light/red_hue_min_wrap", c.red_hue_min_wrap);
  f("feedback_light/green_hue_min", c.green_hue_min);
  f("feedback_light/green_hue_max", c.green_hue_max);
  f("feedback_light/min_lit_fraction", c.min_lit_fraction);
  f("feedback_light/full_lit_fraction", c.full_lit_fraction);
  f("feedback_light/region_margin", c.region_margin);
}

// Checks ranges; throws std::invalid_argument naming the offending key.
void validate(const PerceptionOptions& o);

// Reads options from a YAML file laid out like config/perception.yaml (missing keys keep their defaults).
// Throws std::runtime_error naming the file and key on a malformed value.
PerceptionOptions loadOptionsFile(const std::string& path);

}  // namespace gesture_learning::vision
