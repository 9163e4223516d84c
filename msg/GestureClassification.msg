# What the recogniser made of one finished gesture segment.
Header header                 # stamp = when classification finished; frame = camera frame of the segment
GestureSegment segment        # the segment that was classified (phase == ENDED)
bool valid                    # false when the recogniser could not classify (no model, empty segment, ...)
string error                  # why not, when valid is false
string label                  # name of the most probable class ("" when not valid)
float32 confidence            # probability of that class, 0..1
string[] class_names          # every class the model knows, in model order
float32[] probabilities       # one per class name, sums to 1
float32 processing_ms         # wall time from segment end message to this result, milliseconds
