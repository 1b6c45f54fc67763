"""The bar-plate constraint system of a 3-RPR manipulator in Blaschke–Grünwald parameters
``(q0 : q1 : q2 : q3)`` and its shakiness polynomial.

Seed 001 ("3-RPR manipulator as bar-plate framework", after Husty and Gosselin 2008; the
seed is a talk transcript, see docs/sources.md): the platform point m_i = (a_i, b_i) lies
on the circle of radius r_i about the base point M_i = (A_i, B_i) iff

    c_i = 2 A_i a_i q1^2 - 2 A_i a_i q0^2 + 4 A_i b_i q0 q1 - 4 B_i a_i q0 q1 - 2 B_i b_i q0^2
          + 2 B_i b_i q1^2 + (a_i^2 + b_i^2)(q0^2 + q1^2) - 4 A_i q0 q3 - 4 A_i q1 q2
          + 4 B_i q0 q2 - 4 B_i q1 q3 + 4 a_i q0 q3 - 4 a_i q1 q2 - 4 b_i q0 q2 - 4 b_i q1 q3
          + A_i^2 + B_i^2 + 4 q2^2 + 4 q3^2 - r_i^2 = 0,

and the realizations are the solutions of c_1 = c_2 = c_3 = c_4 = 0 with
c_4 = q0^2 + q1^2 - 1.  The first shakiness variety V_1 is the zero set of
s = det(grad c_1, ..., grad c_4) (gradients in q0..q3), which does not depend on the r_i.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Sequence

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing, determinant
from pipeline.manipulators.model import Manipulator
from pipeline.systems.polysystem import PolySystem

UNKNOWNS = ("q0", "q1", "q2", "q3")


def bar_plate_ring(man: Manipulator) -> PolyRing:
    """``field[q0, q1, q2, q3]``."""
    return PolyRing(man.field, UNKNOWNS)


def circle_constraint(ring: PolyRing, base: Sequence[Poly], platform: Sequence[Poly],
                      radius2: Poly) -> Poly:
    """``c_i`` of the module docstring for ``M_i = base``, ``m_i = platform`` and
    ``r_i^2 = radius2`` (field elements)."""
    q0, q1, q2, q3 = ring.gens
    A, B = (ring.from_field(x) for x in base)
    a, b = (ring.from_field(x) for x in platform)
    c = (2 * A * a * q1 ** 2 - 2 * A * a * q0 ** 2 + 4 * A * b * q0 * q1 - 4 * B * a * q0 * q1
         - 2 * B * b * q0 ** 2 + 2 * B * b * q1 ** 2 + (a * a + b * b) * (q0 ** 2 + q1 ** 2)
         - 4 * A * q0 * q3 - 4 * A * q1 * q2 + 4 * B * q0 * q2 - 4 * B * q1 * q3
         + 4 * a * q0 * q3 - 4 * a * q1 * q2 - 4 * b * q0 * q2 - 4 * b * q1 * q3
         + A * A + B * B + 4 * q2 ** 2 + 4 * q3 ** 2 - ring.from_field(radius2))
    return ring.reduce(c)


def bar_plate_equations(man: Manipulator, legs2: Sequence[Poly]) -> list[Poly]:
    """``c_1, c_2, c_3, c_4`` for the squared leg lengths ``legs2`` (field elements)."""
    ring = bar_plate_ring(man)
    q0, q1, _, _ = ring.gens
    cs = [circle_constraint(ring, man.base[i], man.platform[i], legs2[i]) for i in range(3)]
    return cs + [q0 ** 2 + q1 ** 2 - 1]


def homogeneous_constraints(man: Manipulator, legs2: Sequence[Poly]) -> list[Poly]:
    """The quadratic forms ``C_i = c_i + (A_i^2 + B_i^2 - r_i^2)(q0^2 + q1^2 - 1)``: c_i with
    its constant term multiplied by q0^2 + q1^2, so that C_i = c_i on c_4 = 0 and
    C_i(lambda q) = lambda^2 C_i(q).  A projective pose (q0 : q1 : q2 : q3) satisfies C_i = 0
    for every representative; r_i^2 = C_i(q)|_{r=0} / (q0^2 + q1^2)."""
    ring = bar_plate_ring(man)
    q0, q1, _, _ = ring.gens
    out = []
    for i in range(3):
        c = circle_constraint(ring, man.base[i], man.platform[i], legs2[i])
        A, B = man.base[i]
        const = ring.from_field(A * A + B * B - legs2[i])
        out.append(ring.reduce(c + const * (q0 ** 2 + q1 ** 2 - 1)))
    return out


def squared_leg_lengths(man: Manipulator, pose: Sequence[Poly]) -> tuple[Poly, Poly, Poly]:
    """r_i^2 = |R m_i + t - M_i|^2 at the projective pose ``pose`` (q0^2 + q1^2 != 0):
    C_i(q) with r_i = 0, divided by q0^2 + q1^2 (:func:`homogeneous_constraints`)."""
    ring = bar_plate_ring(man)
    zero = ring.to_field(ring.zero())
    norm = man.field.reduce(pose[0] * pose[0] + pose[1] * pose[1])
    if man.field.is_zero(norm):
        raise ValueError("pose: q0^2 + q1^2 = 0 is not a pose (the line q0 = q1 = 0)")
    inv = man.field.inverse(norm)
    forms = homogeneous_constraints(man, [zero] * 3)
    return tuple(man.field.reduce(ring.evaluate(f, list(pose)) * inv) for f in forms)


def shakiness_polynomial(man: Manipulator) -> Poly:
    """``s = det(grad c_1, ..., grad c_4)`` (module docstring): a quartic form in q0..q3,
    independent of the leg lengths (computed with r_i = 0)."""
    ring = bar_plate_ring(man)
    zero = ring.to_field(ring.zero())
    cs = bar_plate_equations(man, [zero] * 3)
    return determinant([[ring.derivative(c, j) for j in range(4)] for c in cs], ring)


def pose_parameters(cos_half: Poly, sin_half: Poly, tx: Poly, ty: Poly,
                    field: Field | None = None) -> tuple[Poly, Poly, Poly, Poly]:
    """The Blaschke–Grünwald parameters (q0, q1, q2, q3) with q0^2 + q1^2 = 1 of the pose that
    turns the moving frame by the angle phi (cos(phi/2) = ``cos_half``, sin(phi/2) =
    ``sin_half``) and then translates it by t = (tx, ty): q0 = cos(phi/2), q1 = sin(phi/2),
    q2 = (q1 tx - q0 ty)/2, q3 = (q0 tx + q1 ty)/2.  This is the parametrisation under which
    c_i = |R(phi) m_i + t - M_i|^2 - r_i^2 on c_4 = 0 (cos phi = q0^2 - q1^2,
    sin phi = 2 q0 q1, t = (2(q0 q3 + q1 q2), 2(q1 q3 - q0 q2))); field elements in, field
    elements out (reduced in ``field`` if given)."""
    q0, q1 = cos_half, sin_half
    q2 = (q1 * tx - q0 * ty).scale(Fraction(1, 2))
    q3 = (q0 * tx + q1 * ty).scale(Fraction(1, 2))
    out = (q0, q1, q2, q3)
    return tuple(field.reduce(x) for x in out) if field is not None else out


def manipulator_system(man: Manipulator) -> PolySystem:
    """The realizations near the pose (the direct kinematics solutions, at most 6), the leg
    lengths those of the pose.

    A pose with q0^2 + q1^2 = 1 gets the seed's system c_1 = c_2 = c_3 = c_4 = 0 in q0..q3,
    with r_i^2 = C_i(X)|_{r=0}.  Any other representative X of a projective pose
    (q0 : q1 : q2 : q3) gets the chart system n(X) C_i(q) - C_i(X) n(q) = 0 (i = 1, 2, 3;
    C_i with r_i = 0, :func:`homogeneous_constraints`; n = q0^2 + q1^2), which is
    n(X) (C_i - r_i^2 n) with r_i^2 = C_i(X)/n(X) and needs no division, with q1 = 1 (or
    q0 = 1 when q1 = 0) in the other three unknowns.  Both give the same multiplicity: near
    a pose with q0^2 + q1^2 != 0 the solutions of the C_i are lines through the origin,
    c_4 = 0 meets each such line transversally in two points q, -q (the same pose), and the
    chart meets it transversally in one, so the two local rings are isomorphic
    (``docs/background.md``, "3-RPR manipulators")."""
    if man.pose is None:
        raise ValueError("manipulator: a pose is needed for the constraint system")
    fld = man.field
    ring = bar_plate_ring(man)
    zero = ring.to_field(ring.zero())
    forms = homogeneous_constraints(man, [zero] * 3)
    at_pose = [ring.evaluate(f, list(man.pose)) for f in forms]
    if fld.is_zero(man.pose[0] * man.pose[0] + man.pose[1] * man.pose[1] - 1):
        equations = tuple(bar_plate_equations(man, at_pose))
        point = tuple(ring.from_field(x) for x in man.pose)
        return PolySystem(equations, point, fld, UNKNOWNS,
                          ("leg 1 (c_1)", "leg 2 (c_2)", "leg 3 (c_3)", "q0^2 + q1^2 = 1 (c_4)"),
                          "none: Blaschke-Grünwald parameters of the platform, normalised by c_4")
    j = 0 if fld.is_zero(man.pose[1]) else 1
    q0, q1, _, _ = ring.gens
    norm = q0 ** 2 + q1 ** 2
    norm_at_pose = ring.from_field(ring.evaluate(norm, list(man.pose)))
    free = [k for k in range(4) if k != j]
    chart = PolyRing(fld, tuple(UNKNOWNS[k] for k in free))
    equations = tuple(chart.reduce(dehomogenised(ring.reduce(
        norm_at_pose * f - ring.from_field(fx) * norm), j)) for f, fx in zip(forms, at_pose))
    inv = fld.inverse(man.pose[j])
    point = tuple(chart.from_field(fld.reduce(man.pose[k] * inv)) for k in free)
    return PolySystem(equations, point, fld, chart.names,
                      tuple(f"leg {i} (C_{i}, chart {UNKNOWNS[j]} = 1)" for i in (1, 2, 3)),
                      f"none: Blaschke-Grünwald parameters in the chart {UNKNOWNS[j]} = 1")


def dehomogenised(f: Poly, j: int) -> Poly:
    """``f`` in ``field[q0..q3]`` with ``q_j = 1``, as a polynomial in the other three
    unknowns (variable 0 stays the field generator)."""
    terms: dict[tuple[int, ...], Fraction] = {}
    for e, c in f.terms.items():
        key = e[:j + 1] + e[j + 2:]
        terms[key] = terms.get(key, Fraction(0)) + c
    return Poly(f.nvars - 1, terms)
