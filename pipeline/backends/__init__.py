"""Computer algebra back-ends.  They receive :class:`~pipeline.systems.polysystem.PolySystem`
objects only and never import the definition-file parser or the models."""
