// Options of every perception stage as plain structs (as cartographer's node options): filled from
// config/perception.yaml by the nodelet (ROS params) or the video tool (yaml-cpp), passed down, never read from a
// global. Each member initializer is the default; perceptionSettings() declares key, unit and range once for
// every reader (common/settings.h).
// Sizes are relative to the image or to the detected head height, never fixed pixels, so the same config works
// at any resolution and distance.
#pragma once

#include "gesture_learning/common/settings.h"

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
  // hog_svm: added to the decision threshold of the detector file's models. A new camera (other noise, contrast)
  // shifts the scores: > 0 keeps fewer, surer hits, < 0 more.
  double score_offset = 0.0;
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

// The one list of perception's settings (key "section/name" as in config/perception.yaml, unit, range, meaning),
// bound to `o` (which must outlive the group). Every reader goes through it: loadOptionsFile, the Perception
// nodelet's parameter reader, docs/PERCEPTION.md's table.
common::SettingGroup perceptionSettings(PerceptionOptions& o);

// Checks every declared range and the rules between keys; throws common::SettingError (a std::runtime_error)
// naming the offending key.
void validate(const PerceptionOptions& o);

// Reads options from a YAML file laid out like config/perception.yaml (missing keys keep their defaults).
// Throws std::runtime_error naming the file and key: unknown keys, values of another type or out of range.
PerceptionOptions loadOptionsFile(const std::string& path);

}  // namespace gesture_learning::vision
