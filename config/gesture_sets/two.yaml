# The hit/hug experiment of the thesis (§4.1): two emotional states, two gestures.
# gestures: the learner recogniser's classes and its confidence table's rows (recording records these).
gestures: [hit, hug]
# reactions: the learner's repertoire (table columns) and the demonstrator's reaction recogniser's classes.
reactions: [evade, block, hug_back]
# states: the demonstrator's emotional states, the gesture that shows each, the reactions that earn green.
states:
  angry: {gesture: hit, reactions: [evade, block]}
  happy: {gesture: hug, reactions: [hug_back]}
