"""The exact expression parser and polynomial arithmetic, checked against sympy
(an independent implementation)."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
import sympy

from pipeline.algebra.expr import parse, rational_value, to_sympy
from pipeline.algebra.field import QQ
from pipeline.algebra.linalg import independent_rows
from pipeline.algebra.numberfield import radical_field
from pipeline.algebra.poly import Poly, reduce_mod_minpoly
from pipeline.errors import ExpressionError


@pytest.mark.parametrize("text, value", [
    ("3/7", Fraction(3, 7)), ("-2", Fraction(-2)), ("0.25", Fraction(1, 4)),
    ("2^3 - 1", Fraction(7)), ("2**3*(1+1)", Fraction(16)), ("-(1/2)^2", Fraction(-1, 4)),
    ("1 - 2 - 3", Fraction(-4)), ("12/4/3", Fraction(1)),
])
def test_rational_values(text, value):
    assert rational_value(parse(text)) == value


@pytest.mark.parametrize("text", ["", "1 +", "(1", "1)", "2^x", "2^-1", "foo(2)", "1 $ 2",
                                  "3 4", "2^1000"])
def test_malformed_expressions_are_rejected(text):
    with pytest.raises(ExpressionError):
        parse(text)


def _random_poly(rng: random.Random, nvars: int) -> Poly:
    p = Poly(nvars)
    for _ in range(rng.randint(1, 4)):
        e = tuple(rng.randint(0, 2) for _ in range(nvars))
        p = p + Poly(nvars, {e: Fraction(rng.randint(-5, 5), rng.randint(1, 4))})
    return p


def _to_sympy(p: Poly, syms) -> sympy.Expr:
    return sum(sympy.Rational(c.numerator, c.denominator) * sympy.Mul(*[s ** k for s, k in zip(syms, e)])
               for e, c in p.terms.items())


def test_ring_operations_agree_with_sympy():
    rng = random.Random(1)
    syms = sympy.symbols("v0:3")
    for _ in range(30):
        p, q = _random_poly(rng, 3), _random_poly(rng, 3)
        expected = sympy.expand((_to_sympy(p, syms) - 2 * _to_sympy(q, syms)) ** 2 * _to_sympy(q, syms))
        got = _to_sympy(((p - q * 2) ** 2) * q, syms)
        assert sympy.expand(got - expected) == 0


def test_powers_agree_with_sympy():
    rng = random.Random(2)
    syms = sympy.symbols("v0:3")
    for k in range(8):
        p = _random_poly(rng, 3)
        assert sympy.expand(_to_sympy(p ** k, syms) - _to_sympy(p, syms) ** k) == 0


def test_reduction_modulo_minpoly_agrees_with_sympy_rem():
    a = sympy.Symbol("a")
    mp = [Fraction(-3), Fraction(0), Fraction(2), Fraction(0), Fraction(1)]  # a^4 + 2a^2 - 3
    p = (Poly.var(1, 0) + 2) ** 7
    got = _to_sympy(reduce_mod_minpoly(p, mp), [a])
    assert sympy.expand(got - sympy.rem((a + 2) ** 7, a ** 4 + 2 * a ** 2 - 3, a)) == 0


def test_radicals_are_represented_exactly():
    nodes = [parse("sqrt(2)"), parse("sqrt(3)"), parse("sqrt(120*sqrt(10)-255)")]
    field, values = radical_field([n for n in nodes], 1)
    # Q(sqrt2, sqrt3, sqrt10) = Q(sqrt2, sqrt3, sqrt5) has degree 8; the nested radical has a
    # minimal polynomial of degree 4 over Q (sqrt10 in its square) and adds a factor 2
    assert sympy.degree(sympy.minimal_polynomial(to_sympy(nodes[2]), sympy.Symbol("x"))) == 4
    assert not field.is_rational and field.degree == 16
    alpha = sympy.sympify(field.generator)
    value = sum(sympy.Rational(c.numerator, c.denominator) * alpha ** k for k, c in enumerate(field.minpoly))
    assert abs(sympy.N(value, 80)) < 1e-50
    for n in nodes:
        rep = values[n]
        num = sum(float(c) * field.approx ** e[0] for e, c in rep.terms.items())
        assert abs(num - float(to_sympy(n))) < 1e-9


def test_inverse_in_number_field():
    field, values = radical_field([parse("sqrt(2)"), parse("sqrt(5)")], 1)
    x = values[parse("sqrt(2)")] + values[parse("sqrt(5)")] * 3 + 1
    y = field.reduce(x * field.inverse(x))
    assert y == Poly.const(1, 1)


def test_independent_rows_finds_the_rank():
    one, zero = Poly.const(1, 1), Poly(1)
    rows = [[one, zero], [one * 2, zero], [zero, one], [one, one]]
    assert independent_rows(rows, QQ) == [0, 2]


def test_negative_radicand_is_rejected():
    with pytest.raises(ExpressionError, match="real"):
        radical_field([parse("sqrt(-2)")], 1)
