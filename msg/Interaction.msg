# One round of the experiment as the demonstrator lived it; published by demonstrator_node when it lights its LEDs.
Header header                 # stamp = when the light was set (simulated time)
uint32 index                  # 1, 2, ... within the run
string state                  # the demonstrator's emotional state, e.g. "angry"
string gesture                # the gesture it showed, e.g. "hit"
time gesture_start            # simulated time its gesture started
time gesture_end              # ... and ended
string reaction_seen          # what it took the learner's reaction to be ("" = no reaction seen)
float32 reaction_confidence   # its recogniser's confidence in that, 0..1 (1 for the oracle)
bool right                    # the reaction fits the state: green
uint8 light                   # the colour it set: FeedbackLight.GREEN or FeedbackLight.RED
