"""3-RPR manipulators in Blaschke–Grünwald parameters (seed 001, "Application": the bar-plate
model and its shakiness hierarchy); layer 3 of docs/architecture.md, beside the other models."""
