"""Joint screws from geometry and body-fixed screws made spatial, against an independent
computation with 4x4 homogeneous matrices in sympy: ``Y^ = A X^ A^-1`` for the se(3) matrix
``X^`` of a screw (seed 000, "Ad"; docs/background.md, "Linkages")."""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy

from pipeline.algebra.field import QQ, NumberField
from pipeline.algebra.poly import Poly
from pipeline.linkages.body_fixed import is_rotation, joint_screw, spatial_screws


def c(v) -> Poly:
    return Poly.const(1, Fraction(v))


def vec(*vs) -> list[Poly]:
    return [c(v) for v in vs]


def values(ps) -> list[Fraction]:
    return [p.constant_value() for p in ps]


def hat(y) -> sympy.Matrix:
    w, v = y[:3], y[3:]
    return sympy.Matrix([[0, -w[2], w[1], v[0]], [w[2], 0, -w[0], v[1]],
                         [-w[1], w[0], 0, v[2]], [0, 0, 0, 0]])


def unhat(m: sympy.Matrix) -> list:
    return [m[2, 1], m[0, 2], m[1, 0], m[0, 3], m[1, 3], m[2, 3]]


def homogeneous(r, p) -> sympy.Matrix:
    m = sympy.eye(4)
    m[:3, :3] = sympy.Matrix(r)
    m[:3, 3] = sympy.Matrix(p)
    return m


def test_revolute_helical_and_prismatic_screws():
    axis, point = vec(0, 0, 1), vec(1, 2, 0)
    assert values(joint_screw(axis, point, None, QQ)) == [0, 0, 1, 2, -1, 0]   # (e; p x e)
    assert values(joint_screw(axis, point, c(3), QQ)) == [0, 0, 1, 2, -1, 3]   # + h e
    assert values(joint_screw(axis, None, None, QQ)) == [0, 0, 0, 0, 0, 1]     # (0; e)


def test_rotations_are_checked_exactly():
    quarter = [vec(0, -1, 0), vec(1, 0, 0), vec(0, 0, 1)]
    reflection = [vec(1, 0, 0), vec(0, 1, 0), vec(0, 0, -1)]
    thirds = [vec("3/5", "-4/5", 0), vec("4/5", "3/5", 0), vec(0, 0, 1)]
    almost = [vec("3/5", "-4/5", 0), vec("4/5", "3/5", 0), vec(0, 0, "1.0000001")]
    assert is_rotation(quarter, QQ) and is_rotation(thirds, QQ)
    assert not is_rotation(reflection, QQ) and not is_rotation(almost, QQ)


@pytest.mark.parametrize("chain", [
    # (rotation, offset, body screw) per joint, listed from the ground
    [([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 0], [0, 0, 1, 0, 0, 0])],
    [([[0, -1, 0], [1, 0, 0], [0, 0, 1]], [1, 0, 0], [0, 0, 1, 0, 0, 0]),
     ([[1, 0, 0], [0, 0, -1], [0, 1, 0]], [0, 2, 0], [1, 0, 0, 0, 1, 0]),
     (["3/5", "-4/5", 0, "4/5", "3/5", 0, 0, 0, 1], [0, 0, 3], [0, 0, 0, 0, 0, 1])],
])
def test_spatial_screws_equal_the_adjoint_of_the_product_of_frames(chain):
    frames, body, a = [], [], sympy.eye(4)
    expected = []
    for r, p, x in chain:
        rows = r if isinstance(r[0], list) else [r[0:3], r[3:6], r[6:9]]
        frames.append(([vec(*row) for row in rows], vec(*p)))
        body.append(vec(*x))
        a = a * homogeneous([[sympy.Rational(str(v)) for v in row] for row in rows],
                            [sympy.Rational(str(v)) for v in p])
        expected.append(unhat(a * hat([sympy.Rational(str(v)) for v in x]) * a.inv()))
    got = spatial_screws(frames, body, QQ)
    assert [values(y) for y in got] == [[Fraction(str(v)) for v in e] for e in expected]


def test_entries_in_a_number_field_are_reduced():
    # sqrt(2)/2 as a/2 in Q(a), a^2 = 2: the rotation by 45 degrees about z
    mp = NumberField((Fraction(-2), Fraction(0), Fraction(1)), 2 ** 0.5, "sqrt(2)")
    a = Poly.var(1, 0)
    h = a * Fraction(1, 2)
    r = [[h, -h, c(0)], [h, h, c(0)], [c(0), c(0), c(1)]]
    assert is_rotation(r, mp)
    (y,) = spatial_screws([(r, vec(0, 0, 0))], [vec(1, 0, 0, 0, 0, 0)], mp)
    assert y[0] == h and y[1] == h and all(e.is_zero() for e in y[2:])
