"""A constraint-equation file's configuration space ``V = {h = 0}`` as a :class:`PolySystem`."""

from __future__ import annotations

from pipeline.cspaces.model import ConstraintSpace
from pipeline.systems.polysystem import PolySystem


def cspace_system(cs: ConstraintSpace) -> PolySystem:
    """A constraint-equation file as a :class:`PolySystem` (its unknowns are intrinsic
    coordinates: there are no trivial motions to slice away)."""
    point = tuple(cs.ring.from_field(p) for p in cs.point)
    return PolySystem(cs.equations, point, cs.field, cs.variables,
                      tuple(f"equations[{k}]" for k in range(len(cs.equations))),
                      "none: the unknowns are intrinsic coordinates")


