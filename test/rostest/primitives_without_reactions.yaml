# Test data of experiment_no_reactions.test: the two-gesture set's gestures (as in config/primitives.yaml) and none
# of its reactions. The simulator runs it; every reaction goal would be refused.
time_scale: 1.0
perturbation: 0.02
primitives:
  hit:
    role: gesture
    return: 1.0
    tracks:
      - effector: LArm
        waypoints:
          - {t: 0.5, xyz: [-0.04, 0.00, 0.20]}
          - {t: 1.0, xyz: [-0.04, 0.08, 0.20]}
          - {t: 1.5, xyz: [-0.05, 0.08, 0.28]}
      - effector: base
        waypoints:
          - {t: 1.5, pose: [0.25, 0.0, 0.0]}
  hug:
    role: gesture
    return: 1.0
    tracks:
      - effector: LArm
        waypoints:
          - {t: 0.5, xyz: [-0.04, 0.17, 0.10]}
          - {t: 1.5, xyz: [-0.04, 0.17, 0.10]}
      - effector: RArm
        waypoints:
          - {t: 0.5, xyz: [-0.04, -0.17, 0.10]}
          - {t: 1.5, xyz: [-0.04, -0.17, 0.10]}
      - effector: base
        waypoints:
          - {t: 1.5, pose: [0.25, 0.0, 0.0]}
