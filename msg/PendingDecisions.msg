# The decisions the simulator is waiting for before its next step (latched; published each time they change while
# it waits, and once at start). Empty keys: it is not waiting.
Header header          # stamp = the simulated time the clock is held at
string[] keys          # the pending decisions due at or before the next step, earliest first
time[] due             # one per key
