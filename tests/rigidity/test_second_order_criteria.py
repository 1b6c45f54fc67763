"""Each criterion of :func:`second_order_verdict` on stress energies given by hand, where
the answer is known by elementary arguments (stated in each test)."""

from __future__ import annotations

from fractions import Fraction

from pipeline.algebra.field import QQ
from pipeline.algebra.poly import Poly
from pipeline.rigidity.second_order import second_order_verdict
from tests.conftest import needs_singular


def _m(rows):
    return [[Poly.const(1, Fraction(x)) for x in row] for row in rows]


def test_no_flex_and_no_stress():
    assert second_order_verdict([], 0, QQ).second_order_rigid is True
    v = second_order_verdict([], 2, QQ)
    assert (v.prestress_stable, v.second_order_rigid) == (False, False)


def test_one_form():
    # x^2 + y^2 is definite; x^2 - y^2 vanishes on (1, 1), which then extends
    assert second_order_verdict([_m([[1, 0], [0, 1]])], 2, QQ).prestress_stable is True
    v = second_order_verdict([_m([[1, 0], [0, -1]])], 2, QQ)
    assert (v.prestress_stable, v.second_order_rigid) == (False, False)


def test_two_binary_forms_without_definite_combination():
    # x^2 - y^2 and 2xy: no common zero in P^1, but det(alpha A + beta B) = -(alpha^2 +
    # beta^2) < 0, so no combination is definite (Connelly and Whiteley's phenomenon)
    v = second_order_verdict([_m([[1, 0], [0, -1]]), _m([[0, 1], [1, 0]])], 2, QQ)
    assert (v.prestress_stable, v.second_order_rigid) == (False, True)
    # x^2 and 2xy vanish together at [0 : 1]
    v = second_order_verdict([_m([[1, 0], [0, 0]]), _m([[0, 1], [1, 0]])], 2, QQ)
    assert v.second_order_rigid is False
    # x^2 - y^2 and x^2 + 2y^2: a combination (the second) is definite
    v = second_order_verdict([_m([[1, 0], [0, -1]]), _m([[1, 0], [0, 2]])], 2, QQ)
    assert v.prestress_stable is True and v.stress_combination is not None


@needs_singular
def test_three_flexes_certificates():
    # x^2 - y^2 and 2xy on three flexes: Y = identity has trace 0 against both, so no
    # combination is definite; they vanish together on the rational line x = y = 0
    v = second_order_verdict([_m([[1, 0, 0], [0, -1, 0], [0, 0, 0]]),
                              _m([[0, 1, 0], [1, 0, 0], [0, 0, 0]])], 3, QQ)
    assert (v.prestress_stable, v.second_order_rigid) == (False, False)
    assert v.dual_certificate is not None and "linear subspace" in v.criterion
    # x^2 - 2z^2 and y^2 - 3z^2: Y = diag(2, 3, 1) kills both, so no combination is definite;
    # the common zeros (+-sqrt 2, +-sqrt 3, 1) are real but not over Q: Calabi's theorem
    v = second_order_verdict([_m([[1, 0, 0], [0, 0, 0], [0, 0, -2]]),
                              _m([[0, 0, 0], [0, 1, 0], [0, 0, -3]])], 3, QQ)
    assert (v.prestress_stable, v.second_order_rigid) == (False, False)
    assert "Calabi" in v.criterion
    # x^2 - y^2, 2xy, z^2 - x^2: every form in the span has trace 0, so none is definite
    # (Y = identity is a dual certificate); the only common zero over C is 0 (x^2 = y^2 and
    # xy = 0 force x = y = 0, then z^2 = 0): second-order rigid, not prestress stable
    forms = [_m([[1, 0, 0], [0, -1, 0], [0, 0, 0]]), _m([[0, 1, 0], [1, 0, 0], [0, 0, 0]]),
             _m([[-1, 0, 0], [0, 0, 0], [0, 0, 1]])]
    v = second_order_verdict(forms, 3, QQ)
    assert (v.prestress_stable, v.second_order_rigid) == (False, True)
