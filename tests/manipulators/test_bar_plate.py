"""The bar-plate model of a 3-RPR manipulator (no CAS)."""

from __future__ import annotations

from fractions import Fraction

from pipeline.algebra.field import QQ
from pipeline.algebra.poly import Poly
from pipeline.manipulators.model import Manipulator
from pipeline.manipulators.system import bar_plate_ring, shakiness_polynomial


def _point(x, y):
    return (Poly.const(1, x), Poly.const(1, y))


def test_shakiness_polynomial_of_the_seed_design():
    # Seed 001, "3-RPR manipulator as bar-plate framework": base (0,0), (3,0), (1,3), platform
    # (0,0), (1,0), (2,1) give V_1 = {s = 0} with the printed quartic below; our
    # s = det(grad c_1..grad c_4) is -512 times it (the transcript prints it without the
    # constant factor)
    man = Manipulator("seed", "seed 001 design", (_point(0, 0), _point(3, 0), _point(1, 3)),
                      (_point(0, 0), _point(1, 0), _point(2, 1)), QQ)
    ring = bar_plate_ring(man)
    q0, q1, q2, q3 = ring.gens
    published = (5 * q0**3 * q2 - 13 * q0**2 * q1 * q2 - 4 * q0**2 * q1 * q3 + 5 * q0**2 * q2**2
                 + 7 * q0 * q1**2 * q2 + 11 * q0 * q1**2 * q3 - 6 * q0 * q1 * q2**2
                 - 6 * q0 * q1 * q3**2 + 10 * q1**3 * q3 - 5 * q1**2 * q3**2)
    assert shakiness_polynomial(man) == published.scale(Fraction(-512))


def test_a_pose_built_from_geometry_satisfies_the_bar_plate_equations():
    # turn the platform by phi with cos(phi/2) = 3/5, sin(phi/2) = 4/5 (so cos phi = -7/25,
    # sin phi = 24/25 by the double-angle formulas), translate by (1/2, 2), and take as leg
    # lengths the distances |R m_i + t - M_i| computed directly: every c_i vanishes there
    from pipeline.manipulators.system import bar_plate_equations, pose_parameters

    base = [(0, 0), (3, 0), (1, 3)]
    platform = [(0, 0), (1, 0), (2, 1)]
    man = Manipulator("pose", "pose check", tuple(_point(*p) for p in base),
                      tuple(_point(*p) for p in platform), QQ)
    c, s = Fraction(-7, 25), Fraction(24, 25)
    t = (Fraction(1, 2), Fraction(2))
    legs2 = []
    for (A, B), (a, b) in zip(base, platform):
        x, y = c * a - s * b + t[0], s * a + c * b + t[1]
        legs2.append(Poly.const(1, (x - A) ** 2 + (y - B) ** 2))
    q = pose_parameters(*(Poly.const(1, v) for v in (Fraction(3, 5), Fraction(4, 5), *t)))
    ring = bar_plate_ring(man)
    for f in bar_plate_equations(man, legs2):
        assert ring.evaluate(f, list(q)).is_zero()
    # a different translation violates them
    q_wrong = pose_parameters(*(Poly.const(1, v) for v in (Fraction(3, 5), Fraction(4, 5), 1, 2)))
    assert not all(ring.evaluate(f, list(q_wrong)).is_zero() for f in bar_plate_equations(man, legs2))
