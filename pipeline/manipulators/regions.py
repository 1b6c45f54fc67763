"""Where a 3-RPR configuration lies on the first shakiness variety of its bar-joint model, and
the bound n* of seed 001 for that region.

Seed 001 ("3-RPR manipulator as bar-joint framework"; a talk transcript, see
docs/sources.md): with M1 = (0, 0), M2 = (1, 0), M3 = (A3, B3) and the platform points
m_i = (a_i, b_i) in the fixed frame, the determinant of the 8 x 8 rigidity matrix splits
into s1 s2 s3 (:data:`SEED_FACTORS`, printed in the seed):

- s1 = B3: the base triangle is flat (M3 on the line M1 M2);
- s2 = the platform triangle is flat;
- s3: the bar-plate singularity (the leg lines through a common point, or parallel).

With S_i = {s_i = 0} the seed lists the regions S1 \\ (S2 ∪ S3), ..., S1 ∩ S2 ∩ S3 of V1
with the largest multiplicity n* a configuration there can have (:data:`N_STAR`).  A file's
configuration is moved by the similarity z -> (z - M1)/(M2 - M1) (complex notation) to the
seed's normalisation, which changes no s_i from zero to non-zero.
"""

from __future__ import annotations

from dataclasses import dataclass

from pipeline.algebra.expr import Node, evaluate, parse
from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.errors import DefinitionError
from pipeline.manipulators.bar_joint import platform_in_fixed_frame
from pipeline.manipulators.model import Manipulator

COORDINATES = ("A3", "B3", "a1", "b1", "a2", "b2", "a3", "b3")

# The factors as printed in seed 001, "3-RPR manipulator as bar-joint framework" (the
# determinant is their product up to a constant factor).
SEED_FACTORS = {
    "s1": "B3",
    "s2": "a1*b2 - a1*b3 - a2*b1 + a2*b3 + a3*b1 - a3*b2",
    "s3": ("A3*a1*b2*b3 - A3*a2*b1*b3 - B3*a1*a3*b2 + B3*a2*a3*b1 - A3*b1*b2 + A3*b1*b3 "
           "+ B3*a1*b2 - B3*a3*b1 - a1*b2*b3 + a3*b1*b2"),
}

_FACTOR_TREES = tuple(parse(t) for t in SEED_FACTORS.values())

# (s1 = 0, s2 = 0, s3 = 0) -> (region, n*) of seed 001's table.
N_STAR = {
    (True, False, False): ("S1 \\ (S2 ∪ S3)", 2),
    (False, True, False): ("S2 \\ (S1 ∪ S3)", 2),
    (False, False, True): ("S3 \\ (S1 ∪ S2)", 6),
    (True, True, False): ("(S1 ∩ S2) \\ S3", 4),
    (True, False, True): ("(S1 ∩ S3) \\ S2", 12),
    (False, True, True): ("(S2 ∩ S3) \\ S1", 12),
    (True, True, True): ("S1 ∩ S2 ∩ S3", 24),
}
REGULAR = ("off V1 (s1 s2 s3 != 0)", 1)


@dataclass(frozen=True)
class BarJointRegion:
    """The normalised configuration (``coordinates[k]`` for :data:`COORDINATES`), the values
    of s1, s2, s3 there (field elements), the region of V1 and its bound n* (1 off V1)."""

    coordinates: tuple[Poly, ...]
    values: tuple[Poly, Poly, Poly]
    zero: tuple[bool, bool, bool]
    region: str
    n_star: int

    @property
    def flat_triangles(self) -> int:
        """How many of the base and platform triangles are flat (s1 = 0, s2 = 0)."""
        return int(self.zero[0]) + int(self.zero[1])


def normalised(point: tuple[Poly, Poly], m1: tuple[Poly, Poly], d: tuple[Poly, Poly],
               inv_norm: Poly, field: Field) -> tuple[Poly, Poly]:
    """(z - M1)/(M2 - M1) for z = ``point``, d = M2 - M1, ``inv_norm`` = 1/|d|^2."""
    wx, wy = point[0] - m1[0], point[1] - m1[1]
    return (field.reduce((wx * d[0] + wy * d[1]) * inv_norm),
            field.reduce((wy * d[0] - wx * d[1]) * inv_norm))


def seed_factor_values(c: dict[str, Poly], field: Field) -> tuple[Poly, Poly, Poly]:
    """s1, s2, s3 of :data:`SEED_FACTORS` (the printed text itself, parsed) at the
    normalised coordinates ``c``."""
    def leaf(n: Node) -> Poly:
        return c[n[1]] if n[0] == "name" else Poly.const(1, n[1])

    def divide(a: Poly, b: Poly) -> Poly:
        raise ValueError("the seed's factors have no division")

    return tuple(field.reduce(evaluate(t, leaf, divide)) for t in _FACTOR_TREES)


def bar_joint_region(man: Manipulator) -> BarJointRegion:
    """The region of V1 (module docstring) of the manipulator at its pose."""
    fld = man.field
    M1, M2, M3 = man.base
    d = (M2[0] - M1[0], M2[1] - M1[1])
    norm = fld.reduce(d[0] * d[0] + d[1] * d[1])
    if fld.is_zero(norm):
        raise DefinitionError(man.file, "base", "M1 and M2 coincide: the bar-joint model needs "
                                                "a bar M1 M2 of positive length")
    inv = fld.inverse(norm)
    points = [M3] + list(platform_in_fixed_frame(man))
    coords = [x for p in points for x in normalised(p, M1, d, inv, fld)]
    values = seed_factor_values(dict(zip(COORDINATES, coords)), fld)
    zero = tuple(fld.is_zero(v) for v in values)
    region, n_star = N_STAR.get(zero, REGULAR)
    return BarJointRegion(tuple(coords), values, zero, region, n_star)
