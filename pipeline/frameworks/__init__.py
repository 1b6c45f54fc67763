"""Bar-joint frameworks: the model and the builder of the distance system with guidance
equations and the trivial-motion slice (layer 3; docs/background.md, "Frameworks")."""
