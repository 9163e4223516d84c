# Detector evolution (HyperNEAT + novelty search) and Rprop classifier training.
# Read by scripts/evolve_detectors and evaluate_dataset (gesture_learning.evolution.bank.load_settings).
# Every key, its type, default, unit, range and meaning: the settings table in docs/EVOLUTION.md, generated from
# their one declaration (src/gesture_learning/evolution/bank.py, EVOLUTION). This file holds only the values that
# differ from those defaults: none at present (the shipped models were trained with the defaults). A key that is
# not declared (a misspelt one) or a value of the wrong type is refused, with this file and the key named.
# neat_config (default cppn_neat.ini) is relative to this file.
# Example: bank: {detectors: 20}
