"""Exact signs in Q(a) and exact definiteness, against independent numerics: sympy's
high-precision evaluation for signs, numpy's eigenvalues (on well-separated spectra) for the
inertia."""

from __future__ import annotations

import random
from fractions import Fraction

import numpy as np
import sympy

from pipeline.algebra.field import QQ, NumberField
from pipeline.algebra.poly import Poly
from pipeline.rigidity.definite import definiteness


def test_signs_in_a_cubic_field_agree_with_50_digits():
    # a = the real root of a^3 - a - 1 (the plastic number)
    k = NumberField((Fraction(-1), Fraction(-1), Fraction(0), Fraction(1)), 1.324717957244746,
                    "plastic number")
    root = sympy.CRootOf(sympy.Symbol("x") ** 3 - sympy.Symbol("x") - 1, 0)
    rnd = random.Random(1)
    for _ in range(200):
        c = [Fraction(rnd.randint(-50, 50), rnd.randint(1, 9)) for _ in range(3)]
        p = Poly(1, {(e,): v for e, v in enumerate(c) if v})
        exact = sum(sympy.Rational(v.numerator, v.denominator) * root ** e for e, v in enumerate(c))
        value = sympy.N(exact, 50)
        want = 0 if all(v == 0 for v in c) else (1 if value > 0 else -1)
        assert k.sign(p) == want
    # an element very close to zero: a - 1.324717957244746 (a double's worth of digits)
    near = Poly(1, {(1,): Fraction(1), (0,): -Fraction(1324717957244746, 10 ** 15)})
    assert k.sign(near) == (1 if sympy.N(root - sympy.Rational(1324717957244746, 10 ** 15), 40) > 0 else -1)


def test_inertia_agrees_with_numpy():
    rnd = np.random.default_rng(3)
    c = lambda v: Poly.const(1, Fraction(int(v)))  # noqa: E731
    seen = set()
    for _ in range(300):
        n = int(rnd.integers(1, 5))
        q = rnd.integers(-3, 4, size=(n, n))
        diag = rnd.choice([-2, -1, 0, 1, 2], size=n)
        m = q @ np.diag(diag) @ q.T  # inertia given by diag when q is invertible
        w = np.linalg.eigvalsh(m.astype(float))
        tol = 1e-9 * max(1.0, abs(w).max())
        pos, neg = int((w > tol).sum()), int((w < -tol).sum())
        want = ("zero" if pos == neg == 0 else "indefinite" if pos and neg else
                ("positive" if pos == n else "positive-semidefinite") if pos else
                ("negative" if neg == n else "negative-semidefinite"))
        got = definiteness([[c(x) for x in row] for row in m], QQ)
        assert got == want, m
        seen.add(got)
    assert seen == {"positive", "negative", "positive-semidefinite", "negative-semidefinite",
                    "indefinite", "zero"}
