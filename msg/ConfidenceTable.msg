# The learner's state (thesis §7.1): how much it trusts each reaction for each perceived gesture.
uint8 STARTED=0            # the learner node came up (fresh or resumed)
uint8 UPDATED=1            # after a feedback update
uint8 LIGHT_OFF=2          # the other robot's light went off: the table an interaction ends with
Header header              # stamp: simulated time of the light it follows (STARTED: the clock)
uint8 event                # why it was published: STARTED, UPDATED or LIGHT_OFF
string learner             # learner kind, e.g. "confidence_table", "thompson"
string[] gestures          # row names
string[] reactions         # column names
float64[] values           # row-major, len = len(gestures) * len(reactions); meaning depends on the learner
                           #   (confidence for the table, posterior mean success rate for the bandits)
int32[] best               # per row: index of the reaction the learner would pick now (-1 = undecided)
uint32 updates             # feedback updates applied so far
