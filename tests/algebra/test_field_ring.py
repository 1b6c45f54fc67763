"""The field objects QQ and NumberField, and PolyRing (no CAS; sympy is the independent
reference)."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
import sympy

from pipeline.algebra.expr import parse
from pipeline.algebra.field import QQ, NumberField
from pipeline.algebra.numberfield import radical_field
from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing


def _field(*radicals: str):
    return radical_field([parse(r) for r in radicals], 1)


def _random_element(rng: random.Random, degree: int) -> Poly:
    a = Poly.var(1, 0)
    return sum((a ** k * Fraction(rng.randint(-9, 9), rng.randint(1, 5)) for k in range(degree)),
               Poly(1))


@pytest.mark.parametrize("radicals", [(), ("sqrt(2)",), ("sqrt(2)", "sqrt(3)"), ("sqrt(1 + sqrt(2))",)])
def test_inverse_and_zero_test_in_every_field(radicals):
    field, _ = _field(*radicals) if radicals else (QQ, {})
    rng = random.Random(7)
    for _ in range(10):
        x = _random_element(rng, field.degree)
        if x.is_zero():
            continue
        assert field.is_zero(field.reduce(x * field.inverse(x)) - 1)
        assert not field.is_zero(x)


def test_rationals_have_no_minimal_polynomial():
    assert QQ.is_rational and QQ.minpoly is None and QQ.minpoly_text() is None
    assert QQ.describe() == "Q" and QQ.root_bracket() is None
    with pytest.raises(ZeroDivisionError):
        QQ.inverse(Poly(1))


def test_root_bracket_isolates_the_generator():
    # sqrt(2) + sqrt(3) = 3.146...: its minimal polynomial x^4 - 10 x^2 + 1 has two positive
    # roots, so a sign does not single it out; the rationals must isolate it (checked by
    # sympy's exact root count)
    field, _ = _field("sqrt(2)", "sqrt(3)")
    assert field.degree == 4
    lo, hi = (Fraction(t) for t in field.root_bracket())
    assert lo < Fraction(field.approx) < hi
    x = sympy.Symbol("x")
    mp = sympy.Poly(sum(sympy.Rational(c.numerator, c.denominator) * x ** k
                        for k, c in enumerate(field.minpoly)), x)
    assert mp.count_roots(sympy.Rational(lo.numerator, lo.denominator),
                          sympy.Rational(hi.numerator, hi.denominator)) == 1
    k = NumberField((Fraction(-2), Fraction(0), Fraction(1)), -2 ** 0.5, "-sqrt(2)")
    assert k.root_bracket() == ("-", "")


def test_ring_derivative_and_evaluation_agree_with_sympy():
    rng = random.Random(3)
    R = PolyRing(QQ, ("q(1)", "q(2)", "q(3)"))
    syms = sympy.symbols("u1:4")
    for _ in range(5):
        f = R.zero()
        for _ in range(6):
            term = R.const(Fraction(rng.randint(-5, 5), rng.randint(1, 3)))
            for g in R.gens:
                term = term * g ** rng.randint(0, 3)
            f = f + term
        fs = sympy.sympify(R.format(f).replace("q(1)", "u1").replace("q(2)", "u2")
                           .replace("q(3)", "u3"))
        point = [Fraction(rng.randint(-4, 4), rng.randint(1, 4)) for _ in range(3)]
        for j in range(3):
            d = R.derivative(f, j)
            expected = sympy.diff(fs, syms[j]).subs(dict(zip(syms, point)))
            got = R.evaluate(d, [R.field_element(c) for c in point]).constant_value()
            assert sympy.Rational(got.numerator, got.denominator) == expected


def test_ring_over_a_number_field_prints_reduced_generated_names():
    field, values = _field("sqrt(2)")
    R = PolyRing(field, ("z1", "z2"))
    z1, z2 = R.gens
    s2 = R.from_field(values[parse("sqrt(2)")])
    assert R.format(s2 * s2 * z1 - z2) == "2*z1-z2"
    assert R.jacobian_at([z1 * s2 + z2 ** 2], [R.field_element(0), R.field_element(1)]) == \
        [[values[parse("sqrt(2)")], Poly.const(1, 2)]]
    with pytest.raises(ValueError, match="point"):
        R.evaluate(z1, [R.field_element(1)])
