"""The polynomial system that every back-end receives.

A :class:`PolySystem` is the whole interface between models and computer algebra: unknowns
``z_1..z_m`` (names generated here), exact equations in ``Q(a)[z_1..z_m]`` and the
configuration ``X`` whose flexion order is asked for.  Labels are for people only; no label
and no string from a definition file is ever printed into a CAS script.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing


def unknown_names(m: int) -> tuple[str, ...]:
    """The generated names ``z1..zm`` of the unknowns of a system."""
    return tuple(f"z{i}" for i in range(1, m + 1))


@dataclass(frozen=True)
class PresentationOverQ:
    """Texts of a system in a polynomial ring over Q (:meth:`PolySystem.over_q`): the
    variable names, the generators of I, of the maximal ideal m_X, and the coordinates of X
    (one per variable)."""

    names: list[str]
    equations: list[str]
    maximal_ideal: list[str]
    point: list[str]


@dataclass(frozen=True)
class PolySystem:
    """Equations ``f_1 = ... = f_l = 0`` in unknowns ``z_1..z_m`` over ``Q`` or ``Q(a)``.

    Polynomials have ``m + 1`` variables: variable 0 is the field generator ``a`` (absent
    when ``field`` is Q), variable ``i`` is ``z_i``.  ``point`` holds the coordinates of
    ``X`` as field elements.

    The last ``slice_equations`` equations are the linear slice that removes the trivial
    motions (not physical constraints; a perturbation count leaves them alone).
    ``accuracy`` is ``None`` for exact input; otherwise the coordinates of the definition file
    are approximate to within ``accuracy``, the equations were built from them as if exact, and
    only numerical methods may be run.
    """

    equations: tuple[Poly, ...]
    point: tuple[Poly, ...]
    field: Field
    unknown_labels: tuple[str, ...]
    equation_labels: tuple[str, ...]
    trivial_motions: str = ""
    slice_equations: int = 0
    accuracy: Fraction | None = None

    @property
    def m(self) -> int:
        return len(self.point)

    @property
    def exact(self) -> bool:
        return self.accuracy is None

    @property
    def constraint_count(self) -> int:
        """Number of physical constraints (bars and extra equations), before the slice."""
        return len(self.equations) - self.slice_equations

    @property
    def nvars(self) -> int:
        return self.m + 1

    @property
    def ring(self) -> PolyRing:
        """``field[z1..zm]``, the ring of the equations."""
        return PolyRing(self.field, unknown_names(self.m))

    def cas_names(self) -> list[str]:
        """Generated variable names: ``a`` for the field generator, then ``z1..zm``."""
        return ["a"] + list(unknown_names(self.m))

    def unknown_names(self) -> list[str]:
        return self.cas_names()[1:]

    def minpoly_text(self) -> str | None:
        """The minimal polynomial of ``a`` in CAS syntax, or ``None`` over Q."""
        return self.field.minpoly_text()

    def equation_texts(self) -> list[str]:
        ring = self.ring
        return [ring.format(f) for f in self.equations]

    def point_texts(self) -> list[str]:
        ring = self.ring
        return [ring.format(x) for x in self.point]

    def maximal_ideal_texts(self) -> list[str]:
        """Generators ``z_i - X_i`` of the maximal ideal of ``X`` (over ``Q(a)``)."""
        ring = self.ring
        return [ring.format(z - x) for z, x in zip(ring.gens, self.point)]

    def over_q(self) -> "PresentationOverQ":
        """The system for a ring over Q: over Q(a) the generator ``a`` becomes the first
        variable and its minimal polynomial joins the equations and the maximal ideal of X
        (``Q[a, z]/(minpoly) = Q(a)[z]``; ``docs/background.md``, "Number fields")."""
        names, gens = self.unknown_names(), self.equation_texts()
        m_x, point = self.maximal_ideal_texts(), self.point_texts()
        if not self.field.is_rational:
            minpoly = self.minpoly_text()
            names, gens = ["a"] + names, gens + [minpoly]
            m_x, point = [minpoly] + m_x, ["a"] + point
        return PresentationOverQ(names, gens, m_x, point)

    def residuals(self) -> list[Poly]:
        """``f_j(X)`` for every equation, as field elements."""
        values = [None] + list(self.point)
        return [self.field.reduce(f.substitute(values)) for f in self.equations]

    def satisfied_at_point(self) -> bool:
        return all(self.field.is_zero(r) for r in self.residuals())
