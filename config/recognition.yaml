# Recognition (src/recognition, gesture_learning/Recognition nodelet). Loaded as private ROS parameters of the
# nodelet (rosparam load ... /<robot>/recognition) and read by the offline tools (--config). Every key with its
# type, default, unit and range: docs/RECOGNITION.md, Settings (declared in src/recognition/config.cpp).
affinity:
  # Frame distance = mean cost per compared element (body-part vertices by kind, DETAIL vertices matched per hand,
  # edges keyed by the kinds of their ends); unit of positions and lengths = head heights.
  position_weight: 1.0        # cost per head height of vertex displacement
  length_weight: 1.0          # cost per head height of edge-length difference
  angle_weight: 0.5           # cost per radian of edge-angle difference, wrapped to [0, pi]
  missing_vertex_cost: 1.0    # a vertex seen in one frame only
  missing_edge_cost: 1.0      # an edge seen in one frame only
  detail_weight: 0.5          # weight of one DETAIL vertex relative to a body-part vertex
  max_details_per_hand: 8     # most confident details per hand that are matched, 0..8 (exact matching)
  # Similarity = exp(-distance / sigma) if distance <= threshold, else 0 (the pair is rejected as dissimilar).
  sigma: 0.1                  # distance unit of the similarity
  threshold: 0.3              # distance above which frames are dissimilar
min_frames: 3                 # shorter segments are refused with a message (frames)
dtw:
  band_fraction: 0.2          # Sakoe-Chiba band as a fraction of the longer sequence (GRT default 0.2; >= 1 = none)
nodelet:
  detectors_file: ""          # path of detectors.yaml (docs/MODEL_FORMATS.md); "" = cannot classify (reported)
  classifier_file: ""         # path of classifier.yaml
  expected_class_names: []    # [] = accept the model's; else the model must list exactly these, in this order
  expected_substrate_size: 0  # 0 = accept the model's S; else the model must have this S
  buffer_seconds: 30.0        # feature graphs older than this (relative to the newest) are dropped (s)
  segment_wait_s: 0.5         # wait this long for the segment's last feature graph to arrive (s)
  marker_frame: demonstrator/base_footprint  # tf frame of the text marker: the observed robot (sim: on the floor under it)
  marker_height: 0.75         # marker z in marker_frame (m)
  marker_lifetime: 5.0        # seconds the marker stays in rviz
  text_size: 0.08             # marker text height (m)
