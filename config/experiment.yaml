# The integrated two-robot experiment (thesis §4.1). Loaded by launch/experiment.launch into the demonstrator node
# and the experiment monitor. Every key, its type, default, unit, range and meaning: the settings table in
# docs/ARCHITECTURE.md, generated from their one declaration (src/gesture_learning/experiment/settings.py,
# EXPERIMENT). This file holds only the values that differ from those defaults: none at present. A key that is
# not declared (a misspelt one) or a value of the wrong type is refused, with the parameter namespace and the key
# named, and the run ends at start.
# Example: experiment: {interactions: 40, reaction_perception: 'noisy:0.9'}
