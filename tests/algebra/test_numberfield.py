"""Number fields of radicals: each radical's value squares to its radicand exactly, and its
floating-point image agrees with an independent evaluation (sympy, 30 digits)."""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy

from pipeline.algebra.expr import parse, sqrt_nodes
from pipeline.algebra.field import QQ
from pipeline.algebra.numberfield import radical_field
from pipeline.algebra.poly import Poly


def _field_of(*texts: str):
    nodes = [n for t in texts for n in sqrt_nodes(parse(t))]
    return nodes, radical_field(nodes, 1)


@pytest.mark.parametrize("texts", [("sqrt(2)",), ("sqrt(2)", "sqrt(8)", "sqrt(1/2)"),
                                   ("sqrt(3/4)", "sqrt(12)"), ("sqrt(4)", "sqrt(9/16)"),
                                   ("sqrt(2)", "sqrt(3)"), ("sqrt(1 + sqrt(2))",),
                                   ("sqrt(0)", "sqrt(5)"), ("sqrt(99999989)",)])
def test_each_radical_squares_to_its_radicand(texts):
    nodes, (field, values) = _field_of(*texts)
    for node in nodes:
        v = values[node]
        radicand = sympy.sympify(_text(node[1]))
        square = field.reduce(v * v)
        if radicand.is_Rational:
            assert square == Poly.const(1, Fraction(int(radicand.p), int(radicand.q)))
        expected = float(sympy.N(sympy.sqrt(radicand), 30))
        assert abs(field.approx_value(v) - expected) < 1e-12 * (1 + expected)


def test_one_quadratic_field_is_sqrt_of_the_square_free_part():
    _, (field, _) = _field_of("sqrt(8)", "sqrt(1/2)", "sqrt(18)/3")
    assert field.minpoly == (-2, 0, 1) and field.generator == "sqrt(2)"


def test_rational_square_roots_need_no_field():
    _, (field, values) = _field_of("sqrt(4)", "sqrt(9/16)")
    assert field is QQ and sorted(p.terms[(0,)] for p in values.values()) == [Fraction(3, 4), 2]


def test_negative_radicand_is_refused():
    with pytest.raises(ValueError, match="negative"):
        _field_of("sqrt(-2)")


def _text(node) -> str:
    """An expression tree as a sympy-readable string (independent of the pipeline's own
    evaluators)."""
    kind = node[0]
    if kind == "num":
        return f"({node[1]})"
    if kind == "sqrt":
        return f"sqrt({_text(node[1])})"
    if kind == "neg":
        return f"(-{_text(node[1])})"
    if kind == "pow":
        return f"({_text(node[1])})**{node[2]}"
    if kind == "inv":
        return f"(1/{_text(node[1])})"
    op = {"add": "+", "mul": "*"}[kind]
    return "(" + op.join(_text(c) for c in node[1:]) + ")"
