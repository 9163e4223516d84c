# An edge of a feature graph between two vertices (indices into FeatureGraph.vertices).
uint16 source
uint16 target
float32 length   # Euclidean length in head heights (same unit as FeatureVertex.x/y)
float32 angle    # inclination from source to target, radians in (-pi, pi], 0 = pointing right, pi/2 = up
