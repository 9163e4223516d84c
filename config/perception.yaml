# Perception (src/vision, gesture_learning/Perception nodelet, extract_dataset, perception_video). Every key, its
# type, default, unit, range and meaning: the settings table in docs/PERCEPTION.md, generated from their one
# declaration (perceptionSettings in src/vision/options.cpp). This file holds only the values that differ from
# those defaults: none at present. A key that is not declared (a misspelt one) or a value of the wrong type or out
# of range is refused, with this file and the key named. Sizes are relative to the image or to the detected head
# height, never fixed pixels. Loaded as private ROS parameters of the nodelet (launch/perception.launch, which sets
# detector/hog_svm_file, detector/type, segmenter/mode and motion/own_robot over it from its arguments).
# Example:
# motion:
#   colour: false   # MOG2 on grey: about 3x cheaper, blind to equal-brightness colour changes
