# Detector evolution (HyperNEAT + novelty search) and Rprop classifier training.
# Read by scripts/evolve_detectors, train_classifier and evaluate_dataset (gesture_learning.evolution.bank);
# unknown fields are refused. Each item: meaning, unit; every key's type,
# default and range: the table in docs/EVOLUTION.md (bank.EVOLUTION).

substrate:
  size: 10                # S: detectors see S x S affinity matrices (S*S inputs -> 1 tanh output); cells
  weight_threshold: 0.2   # |CPPN output| <= this expresses no connection (HyperNEAT); unitless in [0, 1)
  max_weight: 1.0         # expressed weights are scaled into [-max_weight, max_weight]; unitless

preprocessing:            # the shared preprocessing (gesture_learning.preprocessing), written into detectors.yaml
  resize: inter_area      # N x N -> S x S with cv2.INTER_AREA, or 'none' (then every matrix must be S x S)
  normalisation: minmax   # per-matrix (m - min) / (max - min), or 'none'

neat_config: cppn_neat.ini  # neat-python config of the CPPN genomes, relative to this file

bank:
  detectors: 50           # detectors in the bank, one evolution each; count
  generations: 60         # generations per detector evolution; count
  checkpoint_every: 10    # JSON checkpoint of each evolution every this many generations; generations
  descriptor_examples: 120  # training examples in the behaviour descriptor (class-balanced, seeded); count
  distinct_correlation: 0.98  # two detectors are copies when |corr| of their training outputs >= this

novelty:
  k: 15                   # nearest neighbours (population + archive) whose mean distance is the novelty
  archive_threshold: 0.05 # initial rho_min: RMS descriptor distance above which a genome enters the archive
  lower_after: 5          # rho_min *= lower_factor after this many generations without an archive entry
  lower_factor: 0.95      # Lehman & Stanley: -5 %
  raise_above: 4          # rho_min *= raise_factor when more than this many enter in one generation
  raise_factor: 1.2       # Lehman & Stanley: +20 %
  archive_max_size: 300   # oldest entries leave beyond this; descriptors
  objective_mix: 0.8      # fitness = (1 - mix) * novelty / max novelty + mix * objective; 0 = pure novelty

objective:
  # the classes a detector's objective separates (Fisher ratio of its output, positive classes vs the rest):
  # mixed = detectors 0..K-1 one class each, then seeded random halves; one_vs_rest; random_halves
  targets: mixed
  # fraction of the training rows (per class, seeded, at least 2 each) a detector's objective is measured on, its
  # own subsample per detector (bagging): with 2-4 classes the detectors share dichotomies and, on all rows,
  # evolve into copies of each other; 1 = all rows (no bagging); unitless in (0, 1]
  sample_fraction: 1.0

classifier:               # multi-layer perceptron over the detector outputs (and the pose summary), trained with Rprop
  loss: cross_entropy     # cross_entropy (softmax outputs, L2 penalty; gesture_learning's iRprop-) | squared_error
                          # (OpenCV ANN_MLP's RPROP, no penalty; the default until 2026-12-17)
  l2_penalty: 1.0         # cross_entropy only: loss = sum of -log p(class) + l2_penalty / 2 * sum of squared weights
                          # (inputs standardised); per unit weight^2
  hidden_layers: [32]     # hidden layer sizes; neurons (thesis 300-300 overfits 20-80 examples/class)
  max_iterations: 300     # RPROP iterations (full-batch epochs)
  epsilon: 1.0e-6         # stop when the training error changes less than this
  rprop_dw0: 0.1          # initial RPROP step
  curve_every: 10         # training accuracy recorded every this many iterations (training curve)
  alpha: 1.0              # SIGMOID_SYM slope of the hidden layers
  beta: 1.0               # SIGMOID_SYM amplitude of the hidden layers
  validation_folds: 3     # RPROP iterations chosen by stratified CV inside the training data (0 = max_iterations)
  noise_copies: 0         # input noise, the only weight penalty squared_error has: train on this many jittered copies of every
                          # example as well (0 = off); copies (docs/EVOLUTION.md: it lifts a network
                          # without hidden layer from 0.84 to 0.97 on ten gestures, not the [32] default)
  noise_std: 0.3          # the jitter's standard deviation, in units of each input's std over the training data

pose_summary:             # where the arms are, beside the detector outputs (gesture_learning.pose_summary): the affinity
                          # matrix keeps how a pose changes, not where the body is (mirror gestures, block / hug back)
  time_bins: 3            # equal stretches of the segment, one mean position per vertex each; 0 = detectors only
                          # (the thesis' classifier inputs; also for matrix-only datasets such as digits); bins
  vertices: [left_elbow, right_elbow, left_hand, right_hand]  # body vertices summarised (x, y in head heights each)
  spread: true            # also each coordinate's standard deviation per bin (how far the vertex moves there: a quick
                          # raise that holds vs a slower, higher one; a wave); head heights
