# A tiny hand-made classifier of kind lda for the readers' tests and fuzzers (the 3 detectors of detectors.yaml,
# then a 1-bin summary of the left hand: 5 inputs, 3 classes); not a trained model.
format: gesture_learning/classifier
version: 1
kind: lda
class_names: [hit, hug, wave]
inputs_from: detectors_and_pose_summary
inputs: 5
pose_summary: {time_bins: 1, vertices: [left_hand], spread: false}
input_scale:
- [2.0, 0.1]
- [1.0, 0.0]
- [0.5, -0.2]
- [1.0, 0.3]
- [0.8, -0.1]
coef:
- [0.4, -0.6, 0.2, 1.0, -0.25]
- [-0.3, 0.8, 0.5, -0.5, 0.125]
- [0.0, 0.1, -1.0, 0.25, 0.75]
intercept: [0.05, -0.1, 0.2]
trained_with: {method: lda, library: hand-made}
