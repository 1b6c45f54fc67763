"""The polynomial system every method receives (:class:`~pipeline.systems.polysystem.PolySystem`)
and its floating-point image for the numerical methods (layer 2)."""
