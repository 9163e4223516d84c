# The integrated two-robot experiment (thesis §4.1). Loaded by launch/experiment.launch into the
# demonstrator node and the experiment monitor. Each key's type, default, unit and range: the table in
# docs/ARCHITECTURE.md (experiment/settings.py EXPERIMENT).
experiment:
  gesture_set: two                 # config/gesture_sets/<name>.yaml: states, gestures, reactions
  interactions: 20                 # interactions before the monitor writes the report and the run ends
  seed: 1                          # seeds the demonstrator's choices and the primitives' perturbations
  feedback_duration: 2.0           # s (simulated): how long the demonstrator keeps its LEDs lit
  gesture_timeout: 15.0            # s (simulated), > 0: give up waiting for a reaction after this long; a gesture or
                                   #   reaction taking longer (config/primitives.yaml) is refused at start
  primitive_overrun_s: 5.0         # s (simulated), > 0: a primitive still running this long past its expected duration
                                   #   (last waypoint + return) is stuck: the demonstrator cancels its gesture then, and the
                                   #   monitor reports it
  reaction_perception: vision      # vision | oracle | noisy:P (P = probability the reaction is seen right)
  pause_between: 1.0               # s (simulated): idle time between interactions (lets segmentation close)
  start_settle: 2.0                # s (simulated) from both perceptions' first feature graph to the first gesture:
                                   #   longer than perception's background warm-up (motion/warmup_s)
  startup_retry_s: 5.0             # s (wall): at start-up, subscribe again to a topic that sent nothing for this long
                                   #   (a connection can close as it opens; rospy does not reopen it)
  startup_timeout_s: 120.0         # s (wall): the demonstrator gives up (FATAL, exit 1) if the learner's table or a
                                   #   perception's feature graphs have not come by then
  simulator_timeout_s: 20.0        # s (wall), > 0: the simulator must come up (simulated clock, execute_primitive action
                                   #   server) this long after start-up, else the monitor ends the run with that problem (the
                                   #   report is written within 30 s) and the demonstrator gives up

# Experiment monitor: what counts as trouble (reported live and in the report's Problems section).
silence_s: 2.0                     # s (simulated) without feature graphs from a robot = its perception is silent
interaction_timeout_s: 120.0       # s (simulated) without an interaction (before the first: since both perceptions
                                   #   came up) = the demonstrator is stuck or dead; the run ends
stall_wall_s: 5.0                  # s (wall), > 0: this long without feature graphs from any robot, the monitor asks whether
                                   #   the simulator's process (the /clock publisher) still runs, and ends the run only if it
                                   #   does not: a loaded machine delays graphs, a dead manager refuses connections
