"""The modular count (pipeline/methods/modular.py; docs/background.md, "Modular count").

Expected values: textbook intersection multiplicities (Fulton, "Algebraic Curves", section
3.3: I(P, F ∩ G) for monomial ideals is the number of standard monomials; for y and x^k it is
k), products of factors with known roots, the families' derivations (2^d for the nested flat
triangles, 2^(n-2) for the collinear chains), and the exact `local` method on the same
frameworks.  The unlucky-prime cases are built so that two zeros over Q meet modulo the first
prime of the method, which is the failure the method's second draw must expose.
"""

from __future__ import annotations

from fractions import Fraction

import pytest

from pipeline.algebra.field import QQ
from pipeline.algebra.poly import Poly
from pipeline.api import flexion_order, from_dict
from pipeline.backends import msolve
from pipeline.frameworks.families import collinear_chain, random_henneberg
from pipeline.frameworks.system import framework_system
from pipeline.io.framework_file import load_framework
from pipeline.methods.modular import PRIMES, candidate_primes, modular_method, reduce_modulo
from pipeline.methods.results import INF
from pipeline.systems.polysystem import PolySystem
from tests.conftest import DATA, needs_singular
from tests.methods.test_cross_checks import FILES

X0 = (Fraction(1), Fraction(2))  # X = (1, 2); a zero at the origin would hide sign slips


def plane_system(*polys) -> PolySystem:
    """A system in x, y (variables 1, 2 of three; 0 is the unused field generator) at
    X = (1, 2); ``polys`` are functions of (x - 1, y - 2) built with Poly arithmetic."""
    x, y = Poly.var(3, 1), Poly.var(3, 2)
    u, v = x - 1, y - 2
    eqs = tuple(f(u, v) for f in polys)
    point = tuple(Poly.const(3, c) for c in X0)
    return PolySystem(eqs, point, QQ, ("x", "y"), tuple(f"f{i}" for i in range(len(eqs))))


@pytest.mark.parametrize("polys,mu", [
    ((lambda u, v: u ** 2, lambda u, v: v), 2),
    ((lambda u, v: u ** 2, lambda u, v: v ** 2), 4),
    ((lambda u, v: u ** 3, lambda u, v: v ** 3), 9),
    ((lambda u, v: u ** 2 + v ** 3, lambda u, v: u * v), 5),
    # other zeros beside X: u = 2 is a simple zero, so D = 3 and the bound must exclude it
    ((lambda u, v: u ** 2 * (u - 2), lambda u, v: v), 2),
    ((lambda u, v: u * (u - 3) * (u + 5), lambda u, v: v - u ** 2), 1),
])
def test_textbook_multiplicities(polys, mu):
    m = modular_method(plane_system(*polys), 60)
    assert m.status == "ok", m.message
    assert m.multiplicity == mu
    assert m.local_dimension == 0


def test_a_bound_of_one_is_certified_by_one_draw():
    m = modular_method(plane_system(lambda u, v: u * (u - 3), lambda u, v: v), 60)
    assert m.multiplicity == 1
    assert sum(e.startswith("p = ") for e in m.evidence) == 1
    assert "certified" in m.evidence[-1]


def test_an_unlucky_first_prime_is_overruled_by_the_certified_second_draw():
    # zeros u = 0 and u = p1 over Q meet modulo p1: the first draw bounds mu by 2, the second
    # prime separates them and certifies 1
    p1 = PRIMES[0]
    m = modular_method(plane_system(lambda u, v: u * (u - p1), lambda u, v: v), 60)
    assert m.status == "ok" and m.multiplicity == 1, m.evidence
    assert "mu <= D - D' = 2" in m.evidence[0] and "mu <= D - D' = 1" in m.evidence[1]


def test_draws_that_disagree_are_shown_not_decided():
    # mu = 2 over Q; modulo p1 the simple zero u = p1 joins X: bounds 3 and 2
    p1 = PRIMES[0]
    m = modular_method(plane_system(lambda u, v: u ** 2 * (u - p1), lambda u, v: v), 60)
    assert m.status == "not-decided" and m.multiplicity is None
    assert "[3, 2]" in m.message and "mu <= 2" in m.message


def test_positive_dimensional_ideal_is_not_decided():
    m = modular_method(plane_system(lambda u, v: u * v, lambda u, v: u * (v - 1)), 60)
    assert m.status == "not-decided" and "positive-dimensional" in m.message


def test_number_field_reduces_modulo_a_prime_of_degree_one():
    # Q(sqrt 2): only primes where 2 is a square mod p are used (a -> a root r of a^2 - 2)
    (m,) = flexion_order(load_framework(DATA / "flat_triangle_sqrt2.toml"), ("modular",), 30,
                         peel=False).methods
    assert m.status == "ok" and m.multiplicity == 2, m.message
    system = framework_system(load_framework(DATA / "flat_triangle_sqrt2.toml"))
    for p in list(candidate_primes())[:20]:
        red = reduce_modulo(system, p)
        if p % 8 in (3, 5):  # 2 is not a square mod p
            assert red is None
        else:
            assert red is not None and (red.root ** 2 - 2) % p == 0


def test_approximate_input_does_not_apply():
    fw = from_dict({"name": "approximate triangle", "dimension": 2, "accuracy": 1e-9,
                    "points": {"A": [0, 0], "B": [1.0000000001, 0], "C": [1, 1]},
                    "bars": [["A", "B"], ["B", "C"], ["A", "C"]]}, "approximate")
    (m,) = flexion_order(fw, ("modular",), 30, peel=False).methods
    assert m.status == "not-applicable" and "approximate" in m.message


@pytest.mark.parametrize("name", FILES)
def test_published_values(name):
    # the reference files (each cites its source); flexible ones have a positive-dimensional
    # ideal, which the method must not count
    fw = load_framework(DATA / name)
    (m,) = flexion_order(fw, ("modular",), timeout=120, peel=False).methods
    if fw.expect.flexion_order == INF:
        assert not m.answered and m.status == "not-decided", m.message
    else:
        assert m.status == "ok", m.message
        assert m.multiplicity == fw.expect.flexion_order + 1


def test_time_limit_is_reported():
    fw = from_dict(random_henneberg(12, 2, 12, size=50, edge_split=0.5), "laman 12")
    (m,) = flexion_order(fw, ("modular",), 1.0, peel=False).methods
    assert m.status == "timeout" and "time limit" in m.message
    assert m.seconds < 5


def test_input_never_carries_a_zero_term():
    # msolve 0.10.1 misreads "z1+0" (docs/backends.md, "msolve"): a coefficient that is 0
    # modulo p is left out, and a polynomial that vanishes modulo p is refused
    p = 11
    text = msolve.input_text(["x", "y"], [{(1, 0): 1, (0, 0): 22}, {(0, 1): 5}], p)
    assert text == "x,y\n11\n1*x,\n5*y\n"
    with pytest.raises(ValueError):
        msolve.input_text(["x"], [{(1,): 11}], p)


def test_coordinate_slice_is_transversal_and_removes_the_slice():
    system = framework_system(from_dict(collinear_chain(5), "chain 5"))
    red = reduce_modulo(system, PRIMES[0])
    assert len(red.pinned) == system.slice_equations == 3
    assert len(red.equations) == len(system.equations) - 3
    assert len(red.point) == system.m - 3
    # the motions restricted to the pinned coordinates are independent over Q
    rows = system.equations[-3:]
    minor = [[f.terms.get(tuple(1 if j == c + 1 else 0 for j in range(system.nvars)), 0)
              for c in red.pinned] for f in rows]
    import sympy
    assert sympy.Matrix(minor).det() != 0


@pytest.mark.parametrize("n", [4, 6])
def test_collinear_chains(n):
    # 2^(n-2): the chain's derivation (pipeline.frameworks.families), checked by local
    fw = from_dict(collinear_chain(n), f"chain {n}")
    (m,) = flexion_order(fw, ("modular",), 60, peel=False).methods
    assert m.status == "ok" and m.multiplicity == 2 ** (n - 2), m.evidence


@needs_singular
@pytest.mark.parametrize("n,dimension", [(8, 2), (5, 3)])
def test_agrees_with_local_on_generic_frameworks(n, dimension):
    fw = from_dict(random_henneberg(n, dimension, n, size=50, edge_split=0.5), f"gen {n}")
    res = flexion_order(fw, ("local", "modular"), 120, peel=False)
    local, modular = res.methods
    assert local.status == "ok" and modular.status == "ok", (local.message, modular.message)
    assert modular.multiplicity == local.multiplicity


def test_a_point_that_is_not_a_zero_is_refused():
    # the residual u - p1 at X is divisible by p1: without the exact check, the reduction mod
    # p1 would make X a zero and "certify" multiplicity 1
    m = modular_method(plane_system(lambda u, v: u - PRIMES[0], lambda u, v: v), 60)
    assert m.status == "not-a-zero" and m.multiplicity is None


def test_primes_that_break_the_slice_or_a_denominator_are_skipped():
    p1 = PRIMES[0]
    # B - A = (p1, 0): the rotation's component on B's coordinates vanishes mod p1, so the
    # trivial motions lose rank there and no coordinate slice mod p1 is transversal
    fw = from_dict({"name": "long bar", "dimension": 2, "points": {"A": [0, 0], "B": [p1, 0]},
                    "bars": [["A", "B"]]}, "long bar")
    system = framework_system(fw)
    assert reduce_modulo(system, p1) is None
    (m,) = flexion_order(fw, ("modular",), 30, peel=False).methods
    assert m.status == "ok" and m.multiplicity == 1, m.message
    assert str(p1) not in " ".join(m.evidence)
    # a coefficient 1/p1 cannot be reduced mod p1
    s = plane_system(lambda u, v: u ** 2 * Fraction(1, p1), lambda u, v: v)
    assert reduce_modulo(s, p1) is None
    assert modular_method(s, 60).multiplicity == 2


def test_a_bound_of_one_contradicted_by_the_jacobian_is_a_back_end_error(monkeypatch):
    # mu = 2 at X, so the Jacobian mod p is singular; an msolve that answered D - D' = 1
    # (as the zero-term misreading did, docs/backends.md) must be caught, not certified
    real = msolve.quotient_over_prime

    def one_too_many(names, polys, p, timeout, threads=None):
        run = real(names, polys, p, timeout, threads)
        if "s" in names:
            return msolve.QuotientRun(run.dimension + 1, run.seconds, run.prime)
        return run

    monkeypatch.setattr(msolve, "quotient_over_prime", one_too_many)
    m = modular_method(plane_system(lambda u, v: u ** 2 * (u - 2), lambda u, v: v), 60)
    assert m.status == "cas-error" and "Jacobian" in m.message
