# The colour of the other robot's LEDs as this robot sees it: the learner's only teacher.
uint8 OFF=0
uint8 RED=1
uint8 GREEN=2
Header header          # stamp of the image it was seen in
uint8 colour           # OFF, RED or GREEN
float32 confidence     # 0..1: how sure perception is of the colour
float32 lit_fraction   # fraction of the LED regions that is lit, 0..1
