# Primitives as data. Each is a gesture (shown by the demonstrator) or a reaction (shown by the learner):
# tracks of an effector (LArm, RArm: hand position in the torso frame, x forward, y left, z up, metres; base:
# [x, y, yaw] of the feet relative to the start pose, m and rad) with waypoint times (s from the start).
# mode relative (default, thesis/NAOqi style): waypoints are offsets from the hand position at the start (rest
# posture); mode absolute: positions in the torso frame. Between waypoints the motion eases in and out; after the
# last waypoint the robot returns to the rest posture and its start pose in `return` seconds.
time_scale: 1.0       # [-] multiplies every time below (2.0 = everything twice as slow)
perturbation: 0.02    # [m] thesis App. A: each arm waypoint coordinate moved by uniform(-0.02, 0.02) per execution
primitives:
  hit:
    role: gesture
    description: "angry: raise the left hand and approach (thesis App. A; NAOqi times 5, 10, 15 s scaled x0.1)"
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
    description: "happy: spread both arms and approach (thesis App. A; NAOqi time 5 s scaled x0.1, then approach)"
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
  # --- further gestures for the 4- and 10-gesture experiments (absolute hand positions, torso frame) ---
  raise_left:
    role: gesture
    description: "raise the left arm straight up"
    tracks:
      - effector: LArm
        mode: absolute
        waypoints:
          - {t: 0.6, xyz: [0.03, 0.12, 0.30]}
          - {t: 1.2, xyz: [0.03, 0.12, 0.30]}
  raise_right:
    role: gesture
    description: "raise the right arm straight up"
    tracks:
      - effector: RArm
        mode: absolute
        waypoints:
          - {t: 0.6, xyz: [0.03, -0.12, 0.30]}
          - {t: 1.2, xyz: [0.03, -0.12, 0.30]}
  raise_both:
    role: gesture
    description: "raise both arms straight up"
    tracks:
      - effector: LArm
        mode: absolute
        waypoints:
          - {t: 0.6, xyz: [0.03, 0.12, 0.30]}
          - {t: 1.2, xyz: [0.03, 0.12, 0.30]}
      - effector: RArm
        mode: absolute
        waypoints:
          - {t: 0.6, xyz: [0.03, -0.12, 0.30]}
          - {t: 1.2, xyz: [0.03, -0.12, 0.30]}
  stand_still:
    role: gesture
    description: "do nothing for a while (the no-gesture class)"
    return: 0.0
    tracks:
      - effector: LArm
        waypoints:
          - {t: 1.2, xyz: [0.0, 0.0, 0.0]}
  wave:
    role: gesture
    description: "raise the right hand beside the head and wave it sideways three times"
    tracks:
      - effector: RArm
        mode: absolute
        waypoints:
          - {t: 0.4, xyz: [0.12, -0.17, 0.22]}
          - {t: 0.6, xyz: [0.12, -0.13, 0.22]}
          - {t: 0.8, xyz: [0.12, -0.20, 0.22]}
          - {t: 1.0, xyz: [0.12, -0.13, 0.22]}
          - {t: 1.2, xyz: [0.12, -0.20, 0.22]}
          - {t: 1.4, xyz: [0.12, -0.16, 0.22]}
  point_left:
    role: gesture
    description: "stretch the left arm out to the side, pointing left"
    tracks:
      - effector: LArm
        mode: absolute
        waypoints:
          - {t: 0.6, xyz: [0.06, 0.30, 0.10]}
          - {t: 1.2, xyz: [0.06, 0.30, 0.10]}
  point_right:
    role: gesture
    description: "stretch the right arm out to the side, pointing right"
    tracks:
      - effector: RArm
        mode: absolute
        waypoints:
          - {t: 0.6, xyz: [0.06, -0.30, 0.10]}
          - {t: 1.2, xyz: [0.06, -0.30, 0.10]}
  clap:
    role: gesture
    description: "open both arms, then bring the hands together in front of the chest, twice"
    tracks:
      - effector: LArm
        mode: absolute
        waypoints:
          - {t: 0.3, xyz: [0.15, 0.12, 0.07]}
          - {t: 0.6, xyz: [0.18, 0.025, 0.07]}
          - {t: 0.9, xyz: [0.15, 0.12, 0.07]}
          - {t: 1.2, xyz: [0.18, 0.025, 0.07]}
      - effector: RArm
        mode: absolute
        waypoints:
          - {t: 0.3, xyz: [0.15, -0.12, 0.07]}
          - {t: 0.6, xyz: [0.18, -0.025, 0.07]}
          - {t: 0.9, xyz: [0.15, -0.12, 0.07]}
          - {t: 1.2, xyz: [0.18, -0.025, 0.07]}
  beckon:
    role: gesture
    description: "hold the right hand forward and pull it back towards the body, three times (come here)"
    tracks:
      - effector: RArm
        mode: absolute
        waypoints:
          - {t: 0.4, xyz: [0.20, -0.10, 0.12]}
          - {t: 0.6, xyz: [0.13, -0.10, 0.20]}
          - {t: 0.8, xyz: [0.20, -0.10, 0.12]}
          - {t: 1.0, xyz: [0.13, -0.10, 0.20]}
          - {t: 1.2, xyz: [0.20, -0.10, 0.12]}
          - {t: 1.4, xyz: [0.13, -0.10, 0.20]}
  stop_sign:
    role: gesture
    # The hand goes up in front of the shoulder, palm out. It first stretched straight towards the observer at
    # shoulder height, which a camera sees foreshortened: 17 of 20 executions moved too little to be segmented.
    description: "raise the right hand in front of the shoulder, palm out (stop!)"
    tracks:
      - effector: RArm
        mode: absolute
        waypoints:
          - {t: 0.5, xyz: [0.12, -0.12, 0.26]}
          - {t: 1.2, xyz: [0.12, -0.12, 0.26]}
  # --- learner reactions (thesis §4.1: evade by moving aside or block; hug back) ---
  evade:
    role: reaction
    description: "step 0.3 m to the side, out of the way, and come back"
    tracks:
      - effector: base
        waypoints:
          - {t: 0.7, pose: [0.0, 0.30, 0.0]}
          - {t: 1.2, pose: [0.0, 0.30, 0.0]}
  block:
    role: reaction
    description: "raise both forearms in front of the face"
    tracks:
      - effector: LArm
        mode: absolute
        waypoints:
          - {t: 0.5, xyz: [0.16, 0.04, 0.20]}
          - {t: 1.2, xyz: [0.16, 0.04, 0.20]}
      - effector: RArm
        mode: absolute
        waypoints:
          - {t: 0.5, xyz: [0.16, -0.04, 0.20]}
          - {t: 1.2, xyz: [0.16, -0.04, 0.20]}
  hug_back:
    role: reaction
    description: "spread both arms as the demonstrator's hug does (thesis: hug back)"
    tracks:
      - effector: LArm
        waypoints:
          - {t: 0.5, xyz: [-0.04, 0.17, 0.10]}
          - {t: 1.2, xyz: [-0.04, 0.17, 0.10]}
      - effector: RArm
        waypoints:
          - {t: 0.5, xyz: [-0.04, -0.17, 0.10]}
          - {t: 1.2, xyz: [-0.04, -0.17, 0.10]}
