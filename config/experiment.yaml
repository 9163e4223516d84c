# The integrated two-robot experiment (thesis §4.1). Loaded by launch/experiment.launch into the
# demonstrator node and the experiment monitor.
experiment:
  gesture_set: two                 # config/gesture_sets/<name>.yaml: states, gestures, reactions
  interactions: 20                 # interactions before the monitor writes the report and the run ends
  seed: 1                          # seeds the demonstrator's choices and the primitives' perturbations
  feedback_duration: 2.0           # s (simulated): how long the demonstrator keeps its LEDs lit
  gesture_timeout: 15.0            # s (simulated): give up on a primitive or a reaction after this long
  reaction_perception: vision      # vision | oracle | noisy:P (P = probability the reaction is seen right)
  pause_between: 1.0               # s (simulated): idle time between interactions (lets segmentation close)

