"""The model of a constraint-equation file: a configuration space ``V = {h(q) = 0}`` given
directly by its equations, and a point of it (``docs/background.md``, "Constraint-equation files")."""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing


@dataclass(frozen=True)
class CspaceExpectation:
    delta_diff: int | None
    delta_loc: int | None
    shaky_order: int | None
    c_space_singularity: bool | None
    kinematic_singularity: bool | None
    source: str


@dataclass(frozen=True)
class ConstraintSpace:
    """``V = {h = 0}`` at ``point``: ``equations`` are polynomials in ``a, q1..qn``,
    ``point`` holds field elements (polynomials in ``a`` alone, one variable)."""

    file: str
    name: str
    variables: tuple[str, ...]
    equations: tuple[Poly, ...]
    point: tuple[Poly, ...]
    field: Field
    expect: CspaceExpectation | None
    source: str = ""
    description: str = ""
    #: the definition-file data it was read from (plain JSON types), kept so that an
    #: analysis's raw output can name the model (:mod:`pipeline.analyses.replayed`)
    definition: dict | None = dataclass_field(default=None, compare=False, repr=False)

    @property
    def n(self) -> int:
        return len(self.variables)

    @property
    def ring(self) -> PolyRing:
        """``field[q(1)..q(n)]`` with generated names (the user's names are labels only)."""
        return PolyRing(self.field, tuple(f"q({i})" for i in range(1, self.n + 1)))

    def equation_texts(self) -> list[str]:
        ring = self.ring
        return [ring.format(h) for h in self.equations]

    def point_texts(self) -> list[str]:
        return [p.format(["a"]) for p in self.point]

    def minpoly_text(self) -> str | None:
        return self.field.minpoly_text()

