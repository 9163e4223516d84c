# classifier_lda.yaml with an unknown kind: every reader refuses it naming the field 'kind' (the nodelet keeps running).
format: gesture_learning/classifier
version: 1
kind: svm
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
