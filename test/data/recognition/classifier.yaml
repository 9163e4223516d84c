# A tiny hand-made classifier for the rostest (3 inputs, 2 classes); not a trained model.
format: gesture_learning/classifier
version: 1
class_names: [hit, hug]
inputs: 3
input_scale:
  - [1.0, 0.0]
  - [1.0, 0.0]
  - [1.0, 0.0]
layers:
  - activation: sigmoid_sym
    alpha: 0.6666666666666666
    beta: 1.7159
    weights: [[1.0, -1.0, 0.5], [-1.0, 1.0, -0.5]]
    bias: [0.0, 0.0]
output_scale:
  - [1.0, 0.0]
  - [1.0, 0.0]
probabilities:
  method: softmax
  temperature: 2.0
trained_with: {method: none, library: hand-made, seed: 0}
