"""The local kinematic analysis: cones K^1 ⊃ K^2 ⊃ ..., rank strata, constraint-equation
files, plane curves, and their result types with typed verdicts (layer 6; seed 000)."""

DEFAULT_MAX_ORDER = 4
"""The highest cone K^k computed unless asked otherwise (``flexion linkage --order``); here so
that the command line's parser needs no analysis module."""
