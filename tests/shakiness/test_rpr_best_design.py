"""The design with 14 real poses on V_3 (data/manipulators/rpr_v3_fourteen_real.toml) and its
32 points (the .points.csv beside it), checked without Singular or Macaulay2: sympy builds the
seed's determinants from the design, and every listed point must make all of V_3's generators
vanish to the printed precision; the points must be distinct and 14 of them real, as the data
file says (where its counts come from is written there)."""

from __future__ import annotations

import csv
import itertools

import mpmath
import pytest
import sympy

from pipeline.io.values import read_toml
from tests.conftest import REPO

DESIGN = REPO / "data" / "manipulators" / "rpr_v3_fourteen_real.toml"
POINTS = DESIGN.with_suffix(".points.csv")


def _v3_generators(base, platform):
    q = sympy.symbols("q0:4")
    q0, q1, q2, q3 = q
    c = []
    for (A, B), (a, b) in zip(base, platform):
        c.append(2*A*a*q1**2 - 2*A*a*q0**2 + 4*A*b*q0*q1 - 4*B*a*q0*q1 - 2*B*b*q0**2
                 + 2*B*b*q1**2 + (a**2 + b**2)*(q0**2 + q1**2) - 4*A*q0*q3 - 4*A*q1*q2
                 + 4*B*q0*q2 - 4*B*q1*q3 + 4*a*q0*q3 - 4*a*q1*q2 - 4*b*q0*q2 - 4*b*q1*q3
                 + A**2 + B**2 + 4*q2**2 + 4*q3**2)
    c.append(q0**2 + q1**2 - 1)
    rows = [[sympy.diff(f, v) for v in q] for f in c]
    grad = lambda f: [sympy.diff(f, v) for v in q]  # noqa: E731

    def swapped(f, j):
        return sympy.Matrix([grad(f) if i == j else rows[i] for i in range(4)]).det()

    s = sympy.expand(sympy.Matrix(rows).det())
    level2 = [sympy.expand(swapped(s, j)) for j in range(4)]
    # level 3: row j replaced by the gradient of s_i, evaluated numerically (the polynomials
    # are large); each generator as a function of the point
    return q, rows, [s] + level2, [(f, j) for f in level2 for j in range(4)]


# about 30 s of mpmath at 30 digits (the slow set, docs/architecture.md): the points file is
# data and changes only with it; the hierarchy recording of this design (judged in
# milliseconds) and the main job check the same counts through Singular and Macaulay2
@pytest.mark.slow
def test_the_listed_points_are_the_32_points_of_v3():
    data = read_toml(DESIGN)
    q, rows, low, level3 = _v3_generators(data["base"], data["platform"])
    mpmath.mp.dps = 30
    points = []
    with POINTS.open() as fh:
        for r in csv.DictReader(fh):
            points.append(([mpmath.mpc(r[f"q{j}_re"], r[f"q{j}_im"]) for j in range(4)],
                           r["real"] == "1"))
    assert len(points) == data["expect_hierarchy"]["v3_points"]
    assert sum(real for _, real in points) == data["expect_hierarchy"]["v3_real_points"]
    assert all(all(x.imag == 0 for x in p) for p, real in points if real)
    # relative sizes: |f(p)| against sum |c_m| |p^m| (f's size at p), and |det M| against
    # the product of its row norms (Hadamard's bound); the listed digits allow 1e-28
    fns_low = [(sympy.lambdify(q, f, "mpmath"),
                sympy.lambdify(q, sum(abs(c) * sympy.prod(v ** e for v, e in zip(q, m))
                                      for m, c in sympy.Poly(f, *q).terms()), "mpmath"))
               for f in low]
    rows_fn = [[sympy.lambdify(q, e, "mpmath") for e in row] for row in rows]
    grads = {id(f): [sympy.lambdify(q, sympy.diff(f, v), "mpmath") for v in q]
             for f, _ in level3}
    for p, _ in points:
        size = [abs(x) for x in p]
        for f, f_abs in fns_low:
            assert abs(f(*p)) <= mpmath.mpf(10) ** -24 * f_abs(*size)
        numeric_rows = [[e(*p) for e in row] for row in rows_fn]
        for f, j in level3:
            g = [d(*p) for d in grads[id(f)]]
            m = [g if i == j else numeric_rows[i] for i in range(4)]
            bound = mpmath.fprod(mpmath.norm(mpmath.matrix(r)) for r in m)
            assert abs(mpmath.det(mpmath.matrix(m))) <= mpmath.mpf(10) ** -20 * bound
    for (a, _), (b, _) in itertools.combinations(points, 2):
        assert max(abs(x - y) for x, y in zip(a, b)) > 1e-6   # 32 distinct points
