"""Classical rigidity of frameworks: the rigidity matrix, infinitesimal flexes and self-stresses,
prestress stability and second-order rigidity, generic rigidity by the pebble game."""
