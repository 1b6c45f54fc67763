"""Configuration spaces given by their constraint equations h(q) = 0 and a point: the model
and its polynomial system (layer 3)."""
