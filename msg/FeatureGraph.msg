# The feature graph of one camera frame (thesis §2.8.2): the observed robot's (or person's) body parts and the
# limbs between them. A gesture is the string of feature graphs between a segment's start and end.
Header header                  # stamp and frame of the camera image it was computed from
uint32 image_seq               # header.seq of that image (to pair graphs with frames in bags)
bool subject_found             # false: no head/torso found; vertices then hold only what could be seen
FeatureVertex[] vertices
FeatureEdge[] edges
float32 head_size_px           # detected head height in pixels: the unit of all coordinates
float32 displacement_x         # torso displacement since the gesture's start, head heights (stepping aside)
float32 displacement_y         #   (zero outside a segment)
float32 motion_energy          # fraction of the subject's region that moved in this frame, 0..1
