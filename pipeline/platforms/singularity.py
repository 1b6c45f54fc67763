r"""Singular poses of a Stewart–Gough platform: the leg lines, their rank, the platform's
infinitesimal motion, the singularity surface of a fixed orientation, and architecturally
singular designs (``docs/background.md``, "Singularities of a Stewart–Gough platform").

At a pose, leg i lies on the line through ``b = B_i`` and ``x = R P_i + t`` with direction
``d = x - b``.  A twist of the platform (angular velocity ω, velocity v of the point at the
origin) moves x with velocity ``v + ω × x``, and the leg's squared length changes at the rate
``2 d·(v + ω × x) = 2 (d·v + (b × d)·ω)`` (since ``x × d = b × d``).  So the pose is singular
-- the platform moves infinitesimally with all six legs locked -- exactly when the 6 x 6
matrix of rows ``(b × d, d)`` (the Plücker coordinates of the leg lines, moment and
direction) has rank below 6; its kernel is the platform's infinitesimal motions (ω, v)
(Merlet, "Singular configurations of parallel manipulators and Grassmann geometry", IJRR
8(5), 1989).  The same matrix with ``t`` left symbolic, for the pose's rotation, has a
determinant in ``t``: its zero set is the singularity surface of that orientation, a cubic
for a general platform (Mayer St-Onge and Gosselin, "Singularity analysis and representation
of the general Gough-Stewart platform", IJRR 19(3), 2000).  A design is architecturally
singular when the determinant vanishes at every pose.

Everything here is exact, over the field of the coordinates.

>>> from pipeline.io.platform_file import platform_from_dict
>>> sg = platform_from_dict({"name": "octahedral", "base": [[0, 0, 0], [0, 0, 0], [4, 0, 0],
...     [4, 0, 0], [0, 4, 0], [0, 4, 0]], "platform": [[0, 0, 0], [1, 0, 0], [1, 0, 0],
...     [0, 1, 0], [0, 1, 0], [0, 0, 0]], "quaternion": [1, 0, 0, 0],
...     "translation": [1, 1, 2]})
>>> line_rank(sg), study_jacobian_rank(sg)
(6, 8)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Sequence

from pipeline.algebra.linalg import cross, echelon, rank_kernel
from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing, determinant
from pipeline.platforms.model import StewartGough
from pipeline.platforms.study import conjugate, norm2, pure, quaternion_product
from pipeline.systems.polysystem import unknown_names

SINGULARITY_SCHEMA = "flexion-sg-singularity/1"

#: the names the singularity surface is printed with (the translation's coordinates)
TRANSLATION_NAMES = ("tx", "ty", "tz")


def rotated(E: Sequence, p: Sequence, field) -> tuple:
    """``Δ R p = E p Ē`` (not divided by Δ), as a 3-vector; ``E`` field elements or ring
    elements, ``p`` of the same kind."""
    zero = p[0] - p[0]
    q = quaternion_product(quaternion_product(E, pure(p, zero)), conjugate(E))
    return tuple(field.reduce(x) for x in q[1:])


def leg_rows(base: Sequence, moved: Sequence, field) -> list[list]:
    """The rows ``(b × d, d)``, ``d = x - b``, of the leg lines from the base points ``base``
    to the moved platform points ``moved`` (module docstring)."""
    rows = []
    for b, x in zip(base, moved):
        d = tuple(field.reduce(xi - bi) for xi, bi in zip(x, b))
        rows.append([field.reduce(m) for m in cross(b, d)] + list(d))
    return rows


def moved_points(sg: StewartGough) -> list[tuple]:
    """``R P_i + t`` at the pose (field elements)."""
    from pipeline.platforms.study import moved_point

    return [moved_point(sg.study, p, sg.field) for p in sg.platform]


def line_matrix(sg: StewartGough) -> list[list[Poly]]:
    """The 6 x 6 matrix of the leg lines at the pose (module docstring)."""
    return leg_rows(sg.base, moved_points(sg), sg.field)


def line_rank(sg: StewartGough) -> int:
    """The rank of :func:`line_matrix` (6 at a regular pose)."""
    return line_rank_and_motions(sg)[0]


def line_rank_and_motions(sg: StewartGough) -> tuple[int, list[list[Poly]]]:
    """The rank of :func:`line_matrix` and a basis of its kernel: the platform's
    infinitesimal motions with the legs locked, each ``(ω1, ω2, ω3, v1, v2, v3)`` (none at a
    regular pose)."""
    return rank_kernel(line_matrix(sg), 6, sg.field)


def study_jacobian_rank(sg: StewartGough) -> int:
    """The rank of the 8 x 8 Jacobian of the system of the pose in Study parameters (the six
    leg forms, the Study quadric, the chart; :mod:`pipeline.platforms.system`): 8 exactly when
    the pose is a simple solution.  An independent formulation of the same question as
    :func:`line_rank` (the leg forms, not the leg lines)."""
    from pipeline.platforms.system import platform_system

    system = platform_system(sg)
    return echelon(system.ring.jacobian_at(system.equations, system.point), sg.field).rank


def translation_ring(sg: StewartGough) -> PolyRing:
    """``field[t1, t2, t3]``, the translation left symbolic (generated names)."""
    return PolyRing(sg.field, unknown_names(3))


def orientation_surface(sg: StewartGough, rotation: Sequence[Poly] | None = None
                        ) -> tuple[PolyRing, Poly]:
    """The singularity surface of the orientation ``rotation`` (a quaternion of field
    elements; default the pose's): the determinant of the leg-line matrix with the translation
    ``t = (t1, t2, t3)`` symbolic, a polynomial in t over the field (scaled by the positive
    constant Δ^6)."""
    field = sg.field
    E = tuple(rotation if rotation is not None else sg.study[:4])
    ring = translation_ring(sg)
    delta = ring.from_field(field.reduce(norm2(E)))
    t = ring.gens
    base = [tuple(ring.from_field(c) for c in b) for b in sg.base]
    # Δ x_i = Δ R p_i + Δ t: the rows scaled by Δ leave the zero set unchanged
    moved = [tuple(ring.from_field(c) + delta * tk
                   for c, tk in zip(rotated(E, p, field), t)) for p in sg.platform]
    scaled = [tuple(delta * c for c in b) for b in base]
    rows = []
    for b, bs, x in zip(base, scaled, moved):
        d = tuple(ring.reduce(xi - bi) for xi, bi in zip(x, bs))
        rows.append([ring.reduce(m) for m in cross(b, d)] + list(d))
    return ring, determinant(rows, ring)


def surface_text(ring: PolyRing, p: Poly) -> str:
    """The surface's polynomial with the names tx, ty, tz (and ``a`` for a field generator)."""
    return ring.reduce(p).format(("a",) + TRANSLATION_NAMES)


def degree_in_translation(p: Poly) -> int:
    """The total degree of ``p`` in the translation (variables 1..3 of the ring; -1 for 0)."""
    if p.is_zero():
        return -1
    return max(sum(e for k, e in mono if k > 0) for mono in p.monomials)


class ArchitectureUndecided(TimeoutError):
    """:func:`architecturally_singular` did not finish before its deadline."""


#: the degree of Δ^6 det in the rotation quaternion e (entries of degree 2 in e)
ROTATION_DEGREE = 12


def orientation_grid(degree: int = ROTATION_DEGREE) -> list[tuple[int, int, int]]:
    """The points (i, j, k) of nonnegative integers with i + j + k <= ``degree``.  A
    polynomial in three variables of total degree at most ``degree`` that vanishes at all of
    them is zero: on the plane i = 0 it is a polynomial in two variables vanishing on the
    triangle of the same kind, hence 0 there (the same argument one dimension down), so it
    is e1 Q with Q of degree ``degree - 1`` vanishing at the points with i >= 1, the grid of
    ``degree - 1`` moved by one (induction on the degree; in one variable: a nonzero
    polynomial of degree d has at most d roots).

    >>> len(orientation_grid())
    455
    """
    return [(i, j, k) for i in range(degree + 1) for j in range(degree + 1 - i)
            for k in range(degree + 1 - i - j)]


def architecturally_singular(sg: StewartGough, deadline: float | None = None,
                             first: Poly | None = None) -> tuple[bool, str]:
    """Is the design singular at every pose?  (answer, how it was decided).

    The determinant of the leg-line matrix, scaled by Δ^6, is a polynomial P(e, t),
    homogeneous of degree 12 in the rotation quaternion e.  A nonzero value at one pose
    proves the design is not architecturally singular (the orientations tried first are the
    pose's, whose surface may be given as ``first``, and a few fixed ones).  Otherwise: with
    e0 = 1, P(1, e1, e2, e3, t) has total degree at most 12 in (e1, e2, e3); if the surface
    polynomial in t vanishes identically at the 455 orientations (1, i, j, k), i + j + k <= 12
    (:func:`orientation_grid`), then P(1, e1, e2, e3, t) = 0, hence P = 0 (homogeneity: P(e) =
    e0^12 P(1, e1/e0, ...) where e0 != 0, and by continuity everywhere).  Raises
    :class:`ArchitectureUndecided` at ``deadline`` (``time.monotonic()``)."""
    one = Poly.const(1, 1)
    tries = [tuple(sg.study[:4])] if sg.study is not None else []
    tries += [tuple(Poly.const(1, Fraction(c)) for c in q)
              for q in ((1, 0, 0, 0), (3, 1, -2, 5), (2, -7, 1, 3))]
    for n, E in enumerate(tries):
        p = first if n == 0 and first is not None and sg.study is not None else \
            orientation_surface(sg, E)[1]
        if not p.is_zero():
            what = "the pose's orientation" if sg.study is not None and n == 0 else \
                f"the orientation {[str(x.constant_value()) for x in E]}"
            return False, (f"the singularity surface of {what} is a nonzero polynomial of "
                           f"degree {degree_in_translation(p)} in t")
    grid = orientation_grid()
    for i, j, k in grid:
        if deadline is not None and time.monotonic() > deadline:
            raise ArchitectureUndecided(f"the grid of {len(grid)} orientations was not "
                                        "finished within the time limit")
        E = (one, Poly.const(1, i), Poly.const(1, j), Poly.const(1, k))
        ring, p = orientation_surface(sg, E)
        if not p.is_zero():
            return False, (f"the singularity surface of the orientation (1, {i}, {j}, {k}) is "
                           f"nonzero (degree {degree_in_translation(p)} in t)")
    return True, (f"the surface polynomial in t vanishes at all {len(grid)} orientations "
                  f"(1, i, j, k), i + j + k <= {ROTATION_DEGREE}: the determinant (degree "
                  f"{ROTATION_DEGREE} in e) is zero at every pose")


@dataclass
class PoseSingularity:
    """The answer of ``flexion sg singularity`` for one file (keys in docs/commands.md)."""

    file: str
    name: str
    field: str
    line_rank: int
    study_rank: int
    motions: list[list[str]]
    surface: str
    surface_degree: int
    pose_on_surface: bool
    architecturally_singular: bool | None
    architecture_reason: str
    seconds: float
    evidence: list[str] = field(default_factory=list)

    schema = SINGULARITY_SCHEMA

    @property
    def singular(self) -> bool:
        """The pose is singular: the leg lines have rank below 6."""
        return self.line_rank < 6

    @property
    def agree(self) -> bool:
        """The three say the same: the lines have rank below 6 exactly when the Study
        Jacobian has rank below 8, exactly when the pose's translation is on the surface."""
        return (self.line_rank < 6) == (self.study_rank < 8) == self.pose_on_surface

    @property
    def outcome(self) -> str:
        """``disagree`` when the two ranks and the surface contradict each other, ``undecided`` when the
        architectural test was not finished, else ``ok``."""
        if not self.agree:
            return "disagree"
        return "undecided" if self.architecturally_singular is None else "ok"

    def to_json(self) -> dict[str, Any]:
        return {"schema": SINGULARITY_SCHEMA, "outcome": self.outcome, "file": self.file, "name": self.name, "field": self.field,
                "singular": self.singular, "line_rank": self.line_rank,
                "study_jacobian_rank": self.study_rank, "agree": self.agree,
                "infinitesimal_motions": self.motions, "surface": self.surface,
                "surface_degree": self.surface_degree, "pose_on_surface": self.pose_on_surface,
                "architecturally_singular": self.architecturally_singular,
                "architecture_reason": self.architecture_reason,
                "evidence": self.evidence, "seconds": round(self.seconds, 4)}
