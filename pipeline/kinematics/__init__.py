"""The local kinematic analysis: cones K^1 ⊃ K^2 ⊃ ..., rank strata, constraint-equation
files, plane curves, and their result types with typed verdicts (layer 6; seed 000)."""
