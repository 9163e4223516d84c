# One vertex of a feature graph: a body part of the observed subject in one frame.
# Kinds (one name for one thing across C++, Python and docs):
uint8 HEAD=0
uint8 TORSO=1
uint8 LEFT_SHOULDER=2
uint8 RIGHT_SHOULDER=3
uint8 LEFT_ELBOW=4
uint8 RIGHT_ELBOW=5
uint8 LEFT_HAND=6
uint8 RIGHT_HAND=7
uint8 DETAIL=8          # finer limb detail (finger-like convexity defect near a hand)
uint8 kind
# Position in the subject frame: origin at the torso centre of the first frame of the gesture,
# x to the observer's right, y up, unit = detected head height (so the graph does not change with distance).
float32 x
float32 y
# How sure perception is that this part is where it says: 0 (guess) .. 1 (certain).
float32 confidence
# For DETAIL vertices: index (into the vertex array) of the hand it belongs to; otherwise -1.
int16 parent
