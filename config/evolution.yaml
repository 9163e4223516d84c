# Detector evolution (HyperNEAT + novelty search) and Rprop classifier training.
# Read by scripts/evolve_detectors, train_classifier and evaluate_dataset (gesture_learning.evolution.bank);
# unknown fields are refused. Each item: meaning, unit, default.

substrate:
  size: 10                # S: detectors see S x S affinity matrices (S*S inputs -> 1 tanh output); cells; default 10 (thesis)
  weight_threshold: 0.2   # |CPPN output| <= this expresses no connection (HyperNEAT); unitless in [0, 1); default 0.2
  max_weight: 1.0         # expressed weights are scaled into [-max_weight, max_weight]; unitless; default 1.0

preprocessing:            # the shared preprocessing (gesture_learning.preprocessing), written into detectors.yaml
  resize: inter_area      # N x N -> S x S with cv2.INTER_AREA, or 'none' (then every matrix must be S x S); default inter_area
  normalisation: minmax   # per-matrix (m - min) / (max - min), or 'none'; default minmax

neat_config: cppn_neat.ini  # neat-python config of the CPPN genomes, relative to this file; default cppn_neat.ini

bank:
  detectors: 50           # detectors in the bank, one evolution each; count; default 50 (thesis)
  generations: 60         # generations per detector evolution; count; default 60
  checkpoint_every: 10    # JSON checkpoint of each evolution every this many generations; generations; default 10
  descriptor_examples: 120  # training examples in the behaviour descriptor (class-balanced, seeded); count; default 120
  distinct_correlation: 0.98  # two detectors are copies when |corr| of their training outputs >= this; default 0.98

novelty:
  k: 15                   # nearest neighbours (population + archive) whose mean distance is the novelty; default 15
  archive_threshold: 0.05 # initial rho_min: RMS descriptor distance above which a genome enters the archive; default 0.05
  lower_after: 5          # rho_min *= lower_factor after this many generations without an archive entry; default 5
  lower_factor: 0.95      # default 0.95 (Lehman & Stanley: -5 %)
  raise_above: 4          # rho_min *= raise_factor when more than this many enter in one generation; default 4
  raise_factor: 1.2       # default 1.2 (Lehman & Stanley: +20 %)
  archive_max_size: 300   # oldest entries leave beyond this; descriptors; default 300
  objective_mix: 0.8      # fitness = (1 - mix) * novelty / max novelty + mix * objective; 0 = pure novelty; default 0.8

objective:
  # the classes a detector's objective separates (Fisher ratio of its output, positive classes vs the rest):
  # mixed = detectors 0..K-1 one class each, then seeded random halves; one_vs_rest; random_halves. default mixed
  targets: mixed
  # fraction of the training rows (per class, seeded, at least 2 each) a detector's objective is measured on, its
  # own subsample per detector (bagging): with 2-4 classes the detectors share dichotomies and, on all rows,
  # evolve into copies of each other; 1 = all rows (no bagging); unitless in (0, 1]; default 1.0
  sample_fraction: 1.0

classifier:               # multi-layer perceptron over the detector outputs (and the pose summary), trained with Rprop
  loss: cross_entropy     # cross_entropy (softmax outputs, L2 penalty; gesture_learning's iRprop-) | squared_error
                          # (OpenCV ANN_MLP's RPROP, no penalty; the default until 2026-12-17); default cross_entropy
  l2_penalty: 1.0         # cross_entropy only: loss = sum of -log p(class) + l2_penalty / 2 * sum of squared weights
                          # (inputs standardised); per unit weight^2; default 1.0 (docs/EVOLUTION.md)
  hidden_layers: [32]     # hidden layer sizes; neurons; default [32] (thesis 300-300 overfits 20-80 examples/class)
  max_iterations: 300     # RPROP iterations (full-batch epochs); default 300 (thesis: plateau after ~100)
  epsilon: 1.0e-6         # stop when the training error changes less than this; default 1e-6
  rprop_dw0: 0.1          # initial RPROP step; default 0.1 (OpenCV default)
  curve_every: 10         # training accuracy recorded every this many iterations (training curve); default 10
  alpha: 1.0              # SIGMOID_SYM slope of the hidden layers; default 1.0
  beta: 1.0               # SIGMOID_SYM amplitude of the hidden layers; default 1.0
  validation_folds: 3     # RPROP iterations chosen by stratified CV inside the training data (0 = max_iterations); default 3
  noise_copies: 0         # input noise, the only weight penalty squared_error has: train on this many jittered copies of every
                          # example as well (0 = off); copies; default 0 (docs/EVOLUTION.md: it lifts a network
                          # without hidden layer from 0.84 to 0.97 on ten gestures, not the [32] default)
  noise_std: 0.3          # the jitter's standard deviation, in units of each input's std over the training data; default 0.3

pose_summary:             # where the arms are, beside the detector outputs (gesture_learning.pose_summary): the affinity
                          # matrix keeps how a pose changes, not where the body is (mirror gestures, block / hug back)
  time_bins: 3            # equal stretches of the segment, one mean position per vertex each; 0 = detectors only
                          # (the thesis' classifier inputs; also for matrix-only datasets such as digits); bins; default 3
  vertices: [left_elbow, right_elbow, left_hand, right_hand]  # body vertices summarised (x, y in head heights each); default these four
  spread: true            # also each coordinate's standard deviation per bin (how far the vertex moves there: a quick
                          # raise that holds vs a slower, higher one; a wave); head heights; default true
