# Simulator settings (gesture_learning/Simulator nodelet, render_views, sim_bench, bench/sim.py). Every key, its
# type, default, unit, range and meaning: the settings table in docs/SIMULATOR.md, generated from their one
# declaration (simSettings in src/sim/config.cpp). This file holds only the values that differ from those
# defaults; a key that is not declared (a misspelt one) or a value of the wrong type or out of range is refused,
# with this file and the key named. Loaded as private ROS parameters of the simulator (launch/sim.launch).
# Example: real_time_factor: 0.0   # as fast as the lockstep allows
# [rad] rest posture; every primitive starts and ends here. Joints not listed: 0. Not NAOqi's StandInit (hands
# at (0.12, +-0.125, -0.05) in the torso): from there the thesis' hit waypoints (+0.20 m up, 4 cm back) ask the
# arm to fold tighter than the NAO V5 elbow allows. With the hands in front of the belly, at (0.16, +-0.06, -0.02),
# every thesis waypoint is reachable, 1-3 cm inside the workspace (docs/SIMULATOR.md, "Reachability").
rest_posture:
  LShoulderPitch: 1.024
  LShoulderRoll: -0.127
  LElbowYaw: -1.355
  LElbowRoll: -0.757
  RShoulderPitch: 1.024
  RShoulderRoll: 0.127
  RElbowYaw: 1.355
  RElbowRoll: 0.757
