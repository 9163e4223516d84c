# The start or end of one gesture in a camera stream (thesis future work: gesture segmentation).
uint8 MOTION=0     # found by perception from the motion itself
uint8 ORACLE=1     # taken from the simulator's ground-truth primitive events (ablation only)
uint8 STARTED=0
uint8 ENDED=1
Header header          # stamp of the frame at which the decision was taken
uint32 id              # counts segments of one stream from 1; a STARTED and its ENDED share it
uint8 phase            # STARTED or ENDED
uint8 source           # MOTION or ORACLE
time start             # stamp of the first frame of the gesture
time end               # stamp of the last frame (zero while phase == STARTED)
uint32 frames          # number of feature graphs between start and end (0 while STARTED)
string ground_truth    # primitive name when source == ORACLE, else empty
