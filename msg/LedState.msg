# What a robot's LEDs show (ground truth, published by the simulator).
uint8 OFF=0
uint8 RED=1
uint8 GREEN=2
uint8 BLUE=3
uint8 WHITE=4
Header header
string robot           # robot name, e.g. "demonstrator"
uint8 colour
time until             # when the light switches off again (zero: stays until changed)
