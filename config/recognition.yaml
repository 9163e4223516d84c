# Recognition (src/recognition, gesture_learning/Recognition nodelet, the offline tools' --config). Every key, its
# type, default, unit, range and meaning: the settings table in docs/RECOGNITION.md, generated from their one
# declaration (recognitionSettings in src/recognition/config.cpp). This file holds only the values that differ from
# those defaults: none at present. A key that is not declared (a misspelt one) or a value of the wrong type or out
# of range is refused, with this file and the key named. Loaded as private ROS parameters of the nodelet
# (launch/recognition.launch, experiment.launch), which set nodelet/detectors_file and nodelet/classifier_file.
# Example:
# dtw:
#   band_fraction: 0.1   # a narrower Sakoe-Chiba band
