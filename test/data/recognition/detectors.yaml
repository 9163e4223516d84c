# A tiny hand-made detector bank for the rostest (S = 4, 3 detectors); not an evolved model.
format: gesture_learning/detectors
version: 1
substrate_size: 4
preprocessing:
  resize: inter_area
  normalisation: minmax
activation: tanh
seed: 0
detectors:
  - id: 0
    bias: 0.0
    weights: [1.0, 0.5, 0.0, -0.5, 0.5, 1.0, 0.5, 0.0, 0.0, 0.5, 1.0, 0.5, -0.5, 0.0, 0.5, 1.0]
  - id: 1
    bias: -0.5
    weights: [0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0]
  - id: 2
    bias: 0.2
    weights: [-0.25, 0.25, -0.25, 0.25, 0.25, -0.25, 0.25, -0.25, -0.25, 0.25, -0.25, 0.25, 0.25, -0.25, 0.25, -0.25]
