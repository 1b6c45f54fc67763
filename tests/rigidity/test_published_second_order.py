"""First- and second-order verdicts of ``flexion infinitesimal`` on PyRigi's framework
database, against the published answers (PyRigi's test suite; Connelly and Whiteley 1996 for
the second-order-rigid example, cited in each data file), and every certificate the tool
prints checked independently with sympy: the flexes and stresses against a rigidity matrix
built here from the file's coordinates, the definite stress energy, the dual certificate,
and the common zeros of the energies."""

from __future__ import annotations

import tomllib

import pytest
import sympy

from pipeline.api import infinitesimal_rigidity, load
from tests.conftest import DATA, needs_singular

FILES = sorted((DATA / "pyrigi").glob("*.toml"))


def _value(text, generator):
    return sympy.nsimplify(sympy.sympify(text, locals={"a": generator}), rational=False) \
        if generator is not None else sympy.Rational(text)


def _independent_matrix(path):
    """R(X) from the raw TOML with sympy: row of bar pq = (X_p - X_q) at p, (X_q - X_p) at q."""
    data = tomllib.loads(path.read_text())
    pts = {p: [sympy.sympify(str(c)) for c in xs] for p, xs in data["points"].items()}
    names, d = list(pts), data["dimension"]
    rows = []
    for p, q in data["bars"]:
        row = [0] * (d * len(names))
        for k in range(d):
            row[d * names.index(p) + k] = pts[p][k] - pts[q][k]
            row[d * names.index(q) + k] = pts[q][k] - pts[p][k]
        rows.append(row)
    return sympy.Matrix(rows), names, data


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_published_verdicts(path):
    expect = load(path).expect_rigidity
    res = infinitesimal_rigidity(path)
    if expect is None:
        pytest.skip("no published verdict (PyRigi cannot decide); certificates are checked below")
    for key in ("infinitesimally_rigid", "prestress_stable", "second_order_rigid"):
        want = getattr(expect, key)
        got = res.infinitesimally_rigid if key == "infinitesimally_rigid" else \
            getattr(res.second_order, key)
        if want is not None:
            assert got is want, f"{key}: {got} (published {want}, {expect.source}); {res.second_order.criterion}"


@needs_singular
@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_certificates_hold_independently(path):
    res = infinitesimal_rigidity(path)
    gen = None
    if res.field != "Q":
        gen = sympy.sympify(res.field.split("a = ", 1)[1])
    R, names, data = _independent_matrix(path)
    d = data["dimension"]
    val = lambda t: sympy.simplify(_value(t, gen))  # noqa: E731
    flexes = [sympy.Matrix([val(c) for p in names for c in v[p]]) for v in res.flexes]
    stresses = [sympy.Matrix([[val(w.get(f"bar {p}-{q}", "0")) for p, q in data["bars"]]])
                for w in res.stresses]
    assert R.rank(simplify=True) == res.rank
    for v in flexes:
        assert sympy.simplify(R * v) == sympy.zeros(R.rows, 1)
    for w in stresses:
        assert sympy.simplify(w * R) == sympy.zeros(1, R.cols)
    # the dimensions: nontrivial flexes + trivial flexes = the kernel of R; stresses = left kernel
    assert len(flexes) + res.trivial_flexes == R.cols - res.rank
    assert len(stresses) == R.rows - res.rank
    k = len(flexes)

    def energy(w):
        m = sympy.zeros(k, k)
        for a in range(k):
            for b in range(k):
                total = 0
                for e, (p, q) in enumerate(data["bars"]):
                    i, j = names.index(p), names.index(q)
                    da = [flexes[a][d * i + c] - flexes[a][d * j + c] for c in range(d)]
                    db = [flexes[b][d * i + c] - flexes[b][d * j + c] for c in range(d)]
                    total += w[e] * sum(x * y for x, y in zip(da, db))
                m[a, b] = sympy.simplify(total)
        return m

    so = res.second_order
    if so.stress_combination is not None:
        w = sum((val(c.format(["a"])) * s for c, s in zip(so.stress_combination, stresses)),
                sympy.zeros(1, R.rows))
        assert energy(w).is_positive_definite, "the printed stress combination is not definite"
    energies = [energy(s) for s in stresses]
    if so.dual_certificate is not None:
        y = sympy.Matrix([[val(x.format(["a"])) for x in row] for row in so.dual_certificate])
        assert y.is_positive_definite
        # the certificate is written on the basis of the energies' span; it must annihilate all
        for m in energies:
            assert sympy.simplify((m * y).trace()) == 0
    if so.second_order_rigid and so.stress_combination is None and k > 1:
        xs = sympy.symbols(f"x1:{k + 1}")
        x = sympy.Matrix(xs)
        polys = [sympy.expand((x.T * m * x)[0]) for m in energies]
        assert sympy.groebner([p for p in polys if p != 0], *xs, order="grevlex").is_zero_dimensional
