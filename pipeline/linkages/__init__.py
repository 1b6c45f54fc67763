"""Lower-pair linkages: the model, the screw algebra (cycles, Jacobian, Lie brackets,
body-fixed screws) and the polynomial form of the loop closures (layer 3; seed 000)."""
