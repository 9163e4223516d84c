# The learner's state (thesis §7.1): how much it trusts each reaction for each perceived gesture.
Header header
string learner             # learner kind, e.g. "confidence_table", "thompson"
string[] gestures          # row names
string[] reactions         # column names
float64[] values           # row-major, len = len(gestures) * len(reactions); meaning depends on the learner
                           #   (confidence for the table, posterior mean success rate for the bandits)
int32[] best               # per row: index of the reaction the learner would pick now (-1 = undecided)
uint32 updates             # feedback updates applied so far
