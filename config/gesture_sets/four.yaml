# Four gestures, for the recognition experiment of thesis §6.1 (4 self-made gestures, 75 % there).
gestures: [hit, hug, wave, clap]
