# Perception (src/vision, gesture_learning/Perception nodelet, perception_video tool).
# Loaded as private ROS params of the nodelet (rosparam load ... /<robot>/perception) and by perception_video.
# Sizes are relative to the image or to the detected head height, never fixed pixels. Every key with its type,
# default, unit and range: docs/PERCEPTION.md, Settings (declared in src/vision/options.cpp); others are refused.
working_width: 320          # px; frames of another width are resized to it (aspect kept), 0 = keep
min_input_size: 32          # px; smaller images are rejected with a throttled error
subject_faces_camera: true  # left/right are the subject's own sides (its left appears on the image right)

detector:
  type: hog_svm             # hog_svm (the project's trained NAO detector) | haar (stock cascades, people)
  hog_svm_file: ""          # path of a detector trained by train_subject_detector; "" = $(find gesture_learning)/models/nao_detector.yaml in launch files
  face_cascade: /usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml  # haar: any cascade XML, e.g. the thesis' head_cascade_11.xml
  upper_body_cascade: ""    # haar: cascade for the torso; "" = torso inferred from the head
  head_region_top: 0.0      # fraction of image height; head search region (thesis: upper part)
  head_region_bottom: 0.8   # fraction of image height
  head_region_left: 0.0     # fraction of image width
  head_region_right: 1.0    # fraction of image width
  min_head_fraction: 0.06   # smallest head height searched, fraction of image height
  max_head_fraction: 0.35   # largest head height searched, fraction of image height
  scale_step: 1.12          # ratio between searched head sizes (> 1)
  track_margin: 1.0         # head heights around the last head searched while tracking
  redetect_every: 30        # frames between full searches while tracking, 0 = only when lost
  smoothing: 0.5            # weight of the new box in exponential box smoothing, 1 = none
  max_jump: 1.5             # head heights a head may move per frame; farther hits are false
  hold_frames: 5            # frames the last box is kept when the detector misses
  torso_width_ratio: 1.6    # torso width / head height (overridden by the detector file's measured ratios)
  torso_height_ratio: 2.0   # torso height / head height
  torso_offset_ratio: 0.1   # gap head bottom -> torso top / head height
  hough_min_circles: 0      # Hough-circle verification (thesis §6.3.1): circles a head box needs, 0 = off
  require_torso: true       # a new subject needs a detected torso below its head (hog_svm with a torso model)

motion:
  history: 500              # frames; MOG2 learning rate after warm-up = 1/history
  var_threshold: 16.0       # MOG2 squared Mahalanobis distance of a foreground pixel
  mixtures: 3               # MOG2 Gaussians per pixel
  warmup_s: 1.0             # s of fast background learning at the start (subject assumed still)
  opening_fraction: 0.01    # erosion+dilation kernel, fraction of image width (3 px at 320)
  closing_fraction: 0.015   # hole-closing kernel, fraction of image width, 0 = off
  colour: true              # MOG2 on colour (true) or grey (false, cheaper, blind to equal-brightness colour changes)
  background_refresh: 10    # frames between read-outs of the background image used by the ghost test
  energy_opening: 0.2       # head heights (>= 5 px); extra opening of the mask the motion energy counts, 0 = off
  own_robot: ""              # the robot whose camera this is; its own primitives freeze the background ("" = unknown; the launch files set it)
  stabilise_max_shift: 0.0  # fraction of image width; frames are registered to the background's view (camera jitter) up to this shift, 0 = off (experimental: docs/PERCEPTION.md)
  stabilise_scale: 0.25     # fraction of image size the registration works at (sub-pixel, about 0.5 ms at 0.25)
  stabilise_body_margin: 1.0  # head heights around the observed head and torso that registration leaves out (the body sways)
  jitter_shift: 0.003       # fraction of image width (>= 1 px; 1 px at 320); a foreground pixel of the motion energy that the background up to this far away explains (every channel inside its range there) is camera jitter, not motion; segmentation only, 0 = off
  jitter_tolerance: 0       # levels (0..255); that range widened by this much (a real camera's blur or noise)
  camera_motion_fraction: 0.35  # fraction of the whole image; more foreground than this = the camera moved: the background starts over

limbs:
  min_area: 0.15            # head areas; smaller moving regions are not limbs
  touch_margin: 0.35        # head heights; a limb touches the torso box grown by this
  max_below_torso: 0.5      # head heights below the torso bottom where limbs may end (legs are not limbs)
  max_reach: 4.0            # head heights around the torso box searched for limbs
  shoulder_drop: 0.1        # shoulder below the torso top, fraction of torso height
  elbow_min_depth: 0.12     # head heights; a deeper convexity defect between shoulder and hand is the elbow
  detail_zone: 0.4          # fraction of limb length from the hand tip where details lie
  detail_min_depth: 0.08    # head heights; finger-like defects are at least this deep
  detail_max_depth: 0.6     # head heights; and at most this deep
  max_details: 5            # details per hand
  ghost_window: 0.12        # head heights; half size of the edge window of the ghost test
  ghost_ratio: 1.0          # a hand tip is real if current edges >= ratio * background edges

segmenter:
  mode: motion              # motion | oracle (simulator PrimitiveEvents on `primitive_events`, ablation only)
  oracle_robot: ""          # oracle: robot whose primitives count, "" = any
  # Chosen on 33 simulator sequences (11 gestures x 3 distances, seeds 901-933, not the benchmark's seeds); with
  # motion/jitter_shift on, start and end within 0.3 s in 97 % of them (2026-12-17); the mean over the window with a
  # 0.5 s pause gave 67 % (flicker after the gesture at 1.5 m kept it open). docs/PERCEPTION.md, Segmentation.
  start_threshold: 0.02     # motion energy (moving fraction of the subject region) that starts a gesture
  stop_threshold: 0.010     # motion energy below which the subject is still (hysteresis, <= start)
  energy_window_s: 0.3      # s; motion energy is summarised over this window (a trembling or jittered view flickers)
  energy_statistic: median  # median | mean of the window; the median ignores flicker bursts shorter than half the window
  min_gesture_s: 0.4        # s; shorter motions are not gestures
  min_pause_s: 0.03         # s of stillness that end a gesture: one frame at 30 Hz in which the window's median is still (a pose held mid-gesture stays foreground, so is not still)
  max_gesture_s: 20.0       # s; a segment is closed after this long in any case

feedback_light:
  min_saturation: 120       # HSV saturation (0..255) of a lit LED pixel
  min_value: 110            # HSV value (0..255) of a lit LED pixel
  red_hue_max: 10           # OpenCV hue (0..180): red is hue <= this ..
  red_hue_min_wrap: 170     # ... or hue >= this
  green_hue_min: 45         # green hue range
  green_hue_max: 85         #
  min_lit_fraction: 0.004   # lit pixels / searched pixels below this = OFF
  full_lit_fraction: 0.02   # lit fraction at which the confidence saturates
  region_margin: 0.2        # head heights; searched region = head and torso boxes grown by this
