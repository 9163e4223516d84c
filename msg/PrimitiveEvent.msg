# Ground truth from the simulator: a primitive (gesture or reaction) started or ended on a robot.
# Used for evaluation and for the oracle-segmentation ablation, never by the learner itself.
uint8 STARTED=0
uint8 ENDED=1
Header header          # stamp = simulated time of the event
string robot           # which robot moved, e.g. "demonstrator"
string primitive       # primitive name from config/primitives.yaml, e.g. "hit"
uint8 phase            # STARTED or ENDED
uint32 execution_id    # counts executions per robot from 1; STARTED and ENDED share it
uint32 seed            # seed of the execution's random perturbation
bool success           # for ENDED: every waypoint was reached
