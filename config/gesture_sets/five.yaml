# Five states for the 5-reaction experiment (thesis §7: the emulated table needs 60-80 % accuracy for five).
gestures: [hit, hug, wave, stop_sign, clap]
reactions: [block, hug_back, wave, evade, clap]
states:
  angry: {gesture: hit, reactions: [block]}
  happy: {gesture: hug, reactions: [hug_back]}
  greeting: {gesture: wave, reactions: [wave]}
  scared: {gesture: stop_sign, reactions: [evade]}
  playful: {gesture: clap, reactions: [clap]}
