"""Valid input of any length is read without Python's recursion limit; hostile input is
refused at once by size bounds with one clear message (issue: hardening)."""

from __future__ import annotations

import math
import time
from fractions import Fraction

import pytest

from pipeline.algebra.expr import parse, rational_value, sqrt_nodes
from pipeline.algebra.numberfield import radical_field
from pipeline.errors import ExpressionError


def test_long_sums_deep_parentheses_and_many_signs_are_valid():
    assert rational_value(parse(" + ".join(f"{k}/{k + 1}" for k in range(1500)))) == \
        sum(Fraction(k, k + 1) for k in range(1500))
    assert rational_value(parse("(" * 200 + "3 - 1/2" + ")" * 200)) == Fraction(5, 2)
    assert rational_value(parse("-" * 2000 + "7")) == 7
    assert rational_value(parse("-" * 2001 + "7")) == -7
    assert rational_value(parse("*".join(["2"] * 1500))) == 2 ** 1500
    assert rational_value(parse("1/2/3/4 - 2^3 * 0")) == Fraction(1, 24)


@pytest.mark.parametrize("text, problem", [
    ("((((2^64)^64)^64)^64)^64", "the bits of a coefficient could reach"),
    ("((x_A + y_A + x_B - 4)^64)^64", "the degree could reach 4096"),
    ("((((((x + y)^64)^64)^64)^64)^64)^64", "the degree could reach 68719476736"),
    ("(" * 600 + "1" + ")" * 600, "parentheses nested deeper than 500"),
    ("1" * 1001, "a number of 1001 digits (the limit is 1000)"),
    ("x" * 100_001, "longer than 100000 characters"),
    ("2^100000000000000000000", "is larger than 64"),
])
def test_hostile_expressions_are_refused_quickly(text, problem):
    start = time.perf_counter()
    with pytest.raises(ExpressionError, match=problem.replace("(", "\\(").replace(")", "\\)")):
        parse(text)
    assert time.perf_counter() - start < 2.0


def test_five_square_roots_are_represented_exactly():
    # degree 32: the check is exact (r^2 = radicand in Q(a)) and the values are computed in
    # rational arithmetic, so they agree with math.sqrt to double precision
    primes = (2, 3, 5, 7, 11)
    nodes = [parse(f"sqrt({p})") for p in primes]
    field, values = radical_field(nodes, 1)
    assert field.degree == 32
    for node, p in zip(nodes, primes):
        assert field.is_zero(field.reduce(values[node] ** 2) - p)
        assert math.isclose(field.approx_value(values[node]), math.sqrt(p), rel_tol=1e-14)


def test_field_degree_is_bounded_before_sympy_runs():
    start = time.perf_counter()
    with pytest.raises(ExpressionError, match="degree up to 4096, above the limit of 32"):
        radical_field(sqrt_nodes(parse("sqrt(1 + " * 12 + "2" + ")" * 12)), 1)
    with pytest.raises(ExpressionError, match="degree up to 64"):
        radical_field([parse(f"sqrt({p})") for p in (2, 3, 5, 7, 11, 13)], 1)
    assert time.perf_counter() - start < 2.0
    # square roots of the same square-free part do not count twice
    assert radical_field([parse(t) for t in ("sqrt(2)", "sqrt(8)", "sqrt(3)", "sqrt(12)",
                                             "sqrt(5)", "sqrt(20)", "sqrt(7)")], 1)[0].degree == 16


@pytest.mark.parametrize("body, problem", [
    ("x = " + "1" * 5000, "cannot read a number: Exceeds the limit (4300 digits)"),
    ("A = [" + "9" * 1200 + ", 0]", "points.A[0]: an integer of more than 1000 digits"),
    ('A = ["' + "9" * 1200 + '", 0]', "points.A[0]: cannot read"),
])
def test_huge_integers_are_one_message(write_toml, run_cli, body, problem):
    head = 'name = "t"\ndimension = 2\nbars = [["A", "B"]]\npinned = ["A", "B"]\n'
    text = head + ("[points]\n" + body + "\nB = [1, 0]\n" if body.startswith("A") else body + "\n")
    code, out, err = run_cli("order", write_toml(text))
    assert code == 2 and out == "" and problem in err and len(err.strip().splitlines()) == 1
