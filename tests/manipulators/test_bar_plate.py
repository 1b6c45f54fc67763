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
