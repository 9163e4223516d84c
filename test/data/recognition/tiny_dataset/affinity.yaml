%YAML:1.0
---
format: gesture_learning/affinity_params
version: 1
position_weight: 1.
length_weight: 1.
angle_weight: 5.0000000000000000e-01
missing_vertex_cost: 1.
missing_edge_cost: 1.
detail_weight: 5.0000000000000000e-01
max_details_per_hand: 8
sigma: 1.0000000000000001e-01
threshold: 2.9999999999999999e-01
