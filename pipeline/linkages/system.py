"""A linkage as a polynomial system, so that the framework methods (``flexion order``) and the
local dimension of the configuration space apply to it.

Each revolute joint gets the unknowns ``c_j = cos theta_j``, ``s_j = sin theta_j`` with
``c_j^2 + s_j^2 = 1``; its motion is the rotation ``R = I + s E + (1 - c) E^2`` (E the skew
matrix of the unit axis e, Euler-Rodrigues, seed 000 L782) about the axis through
``p = e x v``, i.e. ``x -> R x + (I - R) p``.  A prismatic joint gets ``d_j`` and the translation
``d_j v``.  Every fundamental cycle gives the 12 entries of the top 3x4 block of
``prod_j M_j^(sigma_j) - I`` (the inverse of a rotation is ``s -> -s``, of a translation
``d -> -d``).  The configuration q = 0 is ``c = 1, s = 0, d = 0``.  A helical joint couples an
angle with a translation linearly, which is not algebraic: such linkages raise
:class:`NotAlgebraic`.  An axis must have a length in the field (``|e|^2`` a square there);
a revolute axis is scaled to unit length, which only reparametrises its joint variable.
"""

from __future__ import annotations

from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing
from pipeline.linkages.model import Linkage
from pipeline.linkages.screws import fundamental_cycles
from pipeline.systems.polysystem import PolySystem, unknown_names


class NotAlgebraic(ValueError):
    """The linkage has no polynomial form here (helical joint, axis length not in the field)."""


def _sqrt_in_field(x: Poly) -> Poly | None:
    """A square root of the field element x when it is a rational square (else None)."""
    from fractions import Fraction
    from math import isqrt

    if not x.is_constant():
        return None
    v = x.constant_value() if not x.is_zero() else Fraction(0)
    if v < 0:
        return None
    n, d = v.numerator, v.denominator
    rn, rd = isqrt(n), isqrt(d)
    return Poly.const(1, Fraction(rn, rd)) if rn * rn == n and rd * rd == d else None


def linkage_system(lk: Linkage) -> PolySystem:
    """The loop constraints of ``lk`` as polynomials (see the module docstring)."""
    if lk.parameters:
        raise NotAlgebraic(f"symbolic parameters ({', '.join(lk.parameters)}) need values: the "
                           "multiplicity is computed for numbers")
    red = lk.field.reduce
    kinds, labels, axis_length2 = [], [], []
    for j, y in enumerate(lk.screws):
        w, v = y[:3], y[3:]
        ww = red(sum((a * a for a in w), Poly(1)))
        axis_length2.append(ww)
        wv = red(sum((a * b for a, b in zip(w, v)), Poly(1)))
        name = lk.joint_names[j]
        if ww.is_zero():
            kinds.append("P")
            labels.append(f"d_{name}")
        elif wv.is_zero():
            kinds.append("R")
            labels += [f"c_{name}", f"s_{name}"]
        else:
            raise NotAlgebraic(f"joint {name} is helical: its motion is not algebraic in the "
                               "joint variable")
    ring = PolyRing(lk.field, unknown_names(len(labels)))
    nv = ring.nvars
    unknowns = iter(ring.gens)
    equations, eq_labels, point = [], [], []
    motion: dict[int, tuple] = {}
    for j, y in enumerate(lk.screws):
        w, v = [ring.from_field(a) for a in y[:3]], [ring.from_field(a) for a in y[3:]]
        if kinds[j] == "P":
            d = next(unknowns)
            point.append(ring.zero())
            motion[j] = ("P", d, v)
            continue
        c, s = next(unknowns), next(unknowns)
        point += [ring.const(1), ring.zero()]
        length = _sqrt_in_field(axis_length2[j])
        if length is None:
            raise NotAlgebraic(f"joint {lk.joint_names[j]}: |e|^2 is not a square in the field; "
                               "give the axis with unit length")
        inv_len = ring.from_field(lk.field.inverse(length))
        e = [red(a * inv_len) for a in w]
        vv = [red(a * inv_len) for a in v]
        p0 = [e[1] * vv[2] - e[2] * vv[1], e[2] * vv[0] - e[0] * vv[2], e[0] * vv[1] - e[1] * vv[0]]
        equations.append(red(c * c + s * s - 1))
        eq_labels.append(f"cos^2 + sin^2 = 1 at joint {lk.joint_names[j]}")
        motion[j] = ("R", c, s, e, [red(a) for a in p0])
    for l, cycle in enumerate(fundamental_cycles(lk), start=1):
        prod = _identity(nv)
        for j, sigma in cycle:
            prod = [[red(x) for x in row] for row in _matmul(prod, _joint_matrix(motion[j], sigma, nv))]
        for r in range(3):
            for col in range(4):
                f = red(prod[r][col] - (ring.const(1) if r == col else ring.zero()))
                if not f.is_zero():
                    equations.append(f)
                    eq_labels.append(f"cycle {l}, entry ({r + 1},{col + 1})")
    return PolySystem(tuple(equations), tuple(point), lk.field, tuple(labels), tuple(eq_labels),
                      "none: the joint variables are intrinsic coordinates")


def _identity(nv: int) -> list[list[Poly]]:
    return [[Poly.const(nv, 1) if i == j else Poly(nv) for j in range(4)] for i in range(4)]


def _matmul(a: list[list[Poly]], b: list[list[Poly]]) -> list[list[Poly]]:
    nv = a[0][0].nvars
    return [[sum((a[i][k] * b[k][j] for k in range(4)), Poly(nv)) for j in range(4)] for i in range(4)]


def _joint_matrix(m: tuple, sigma: int, nv: int) -> list[list[Poly]]:
    """The 4x4 motion of one joint, or its inverse for sigma = -1."""
    out = _identity(nv)
    if m[0] == "P":
        _, d, v = m
        for i in range(3):
            out[i][3] = d * v[i] * sigma
        return out
    _, c, s, e, p = m
    s = s * sigma
    E = [[Poly(nv), -e[2], e[1]], [e[2], Poly(nv), -e[0]], [-e[1], e[0], Poly(nv)]]
    E2 = [[sum((E[i][k] * E[k][j] for k in range(3)), Poly(nv)) for j in range(3)] for i in range(3)]
    one = Poly.const(nv, 1)
    R = [[(one if i == j else Poly(nv)) + s * E[i][j] + (one - c) * E2[i][j] for j in range(3)]
         for i in range(3)]
    for i in range(3):
        for j in range(3):
            out[i][j] = R[i][j]
        out[i][3] = p[i] - sum((R[i][k] * p[k] for k in range(3)), Poly(nv))
    return out
