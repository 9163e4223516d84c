# Ten gestures, for the recognition experiment of thesis §6.2 (10 ChaLearn gestures, 50 % there).
# stand_still is left out on purpose: it has no motion, so motion segmentation finds no gesture in it.
gestures: [hit, hug, raise_left, raise_right, raise_both, wave, point_left, point_right, clap, stop_sign]
