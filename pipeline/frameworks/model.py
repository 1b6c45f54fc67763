"""The model of a bar-joint framework in a configuration X (``docs/background.md``,
"Frameworks and their constraint system")."""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field
from fractions import Fraction

from pipeline.algebra.expr import Node
from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly


@dataclass(frozen=True)
class Expectation:
    """Published values for the regression suite (``[expect]``)."""

    flexion_order: int | str | None  # integer or "inf"
    multiplicity: int | None
    source: str
    timeout: float | None = None      # seconds per method in the regression (a known slow case)


@dataclass(frozen=True)
class RigidityExpectation:
    """Published first- and second-order verdicts (``[expect_rigidity]``), each True, False
    or None (not stated), with their citation; checked by the test suite."""

    infinitesimally_rigid: bool | None
    prestress_stable: bool | None
    second_order_rigid: bool | None
    source: str


@dataclass(frozen=True)
class ClassicalExpectation:
    """Published classical analysis (``[expect_classical]``): Stachel's sequence as pairs
    (k, N(k)), N(k) an integer or ``"inf"``, with its citation; checked by the test suite."""

    sequence: tuple[tuple[int, int | str], ...]
    source: str


@dataclass(frozen=True)
class Framework:
    """A bar-joint framework in a configuration X, with exact coordinates in Q or Q(a).

    Coordinates are field elements (polynomials in the single variable ``a``).  ``derived``
    maps a name to its affine combination ``{point: weight}`` (weights sum to 1).
    """

    file: str
    name: str
    dimension: int
    points: dict[str, tuple[Poly, ...]]
    field: Field
    derived: dict[str, dict[str, Fraction]]
    bars: tuple[tuple[str, str], ...]
    equations: tuple[tuple[str, Node], ...]
    radicals: dict[Node, Poly]
    pinned: tuple[str, ...] | None
    expect: Expectation | None
    source: str = ""
    description: str = ""
    accuracy: Fraction | None = None
    expect_rigidity: RigidityExpectation | None = None
    expect_classical: ClassicalExpectation | None = None
    #: the definition-file data it was read from (plain JSON types), kept so that an
    #: analysis's raw output can name the model (:mod:`pipeline.analyses.replayed`)
    definition: dict | None = dataclass_field(default=None, compare=False, repr=False)

    @property
    def free_points(self) -> list[str]:
        """The points that are not pinned, in the file's order: their coordinates are the
        unknowns."""
        return [p for p in self.points if self.pinned is None or p not in self.pinned]

    @property
    def unknown_labels(self) -> tuple[str, ...]:
        """The unknowns' labels ``x_P``, ``y_P`` (``z_P``) of the free points, in order."""
        return tuple(f"{ax}_{p}" for p in self.free_points for ax in "xyz"[: self.dimension])

    def coordinates(self, name: str) -> tuple[Poly, ...]:
        """Coordinates at X of a point or a derived point."""
        if name in self.points:
            return self.points[name]
        out = []
        for k in range(self.dimension):
            v = Poly(1)
            for p, w in self.derived[name].items():
                v = v + self.points[p][k].scale(w)
            out.append(self.field.reduce(v))
        return tuple(out)
