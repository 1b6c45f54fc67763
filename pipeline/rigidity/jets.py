"""The conditions of a (k, n)-flex in the free jets (``docs/background.md``, "Classical
higher-order flexes"; the reduction is described in :mod:`pipeline.rigidity.classical`).

The coefficient of t^j in ``f(X + z_k t^k + ... )`` is ``J z_j + Q_j`` with Q_j a polynomial
in ``z_k .. z_(j-k)``; it vanishes iff ``W^T Q_j = 0`` (W a basis of the left kernel of the
Jacobian J at X) and ``z_j = -J^+ Q_j + N y_j`` (J^+ the inverse on a pivot block, N a kernel
basis, y_j free).  :func:`jet_conditions` returns the conditions ``W^T Q_j`` for j = k..n as
polynomials in the free jets y_k .. y_(n-k), over the field of X.
"""

from __future__ import annotations

from dataclasses import dataclass

from pipeline.algebra.linalg import echelon
from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing
from pipeline.systems.polysystem import PolySystem


@dataclass(frozen=True)
class JetConditions:
    """The conditions of a (k, n)-flex in the free jets: ``ring`` has the variables
    ``y(1..)`` (d per order, orders k..n-k), ``leading`` the indices (0-based) of the y_k
    coordinates, ``conditions`` the polynomials that must vanish and ``order_of`` the order j
    of the coefficient each comes from (a (k, n')-flex with n' < n needs those with j <= n')."""

    k: int
    n: int
    d: int
    ring: PolyRing
    leading: tuple[int, ...]
    conditions: tuple[Poly, ...]
    order_of: tuple[int, ...] = ()


def jet_conditions(system: PolySystem, k: int, n: int) -> JetConditions:
    """The conditions of a (k, n)-flex of ``system`` at X (module docstring)."""
    if not 1 <= k <= n:
        raise ValueError(f"k, n: a (k, n)-flex needs 1 <= k <= n, got ({k}, {n})")
    f, m = system.field, system.m
    sring = system.ring
    jac = sring.jacobian_at(list(system.equations), list(system.point))
    e = echelon(jac, f)
    d = len(e.kernel)
    orders = list(range(k, max(k, n - k) + 1))  # y_k and the jets that enter the conditions
    ring = PolyRing(f, tuple(f"y({i})" for i in range(1, d * len(orders) + 1)))
    nv = ring.nvars

    def const(x: Poly) -> Poly:
        return x.extended(nv)

    # f(X + h) with h the unknowns: the equations shifted to X
    shift = [None] + [sring.gens[i] + sring.from_field(x) for i, x in enumerate(system.point)]
    shifted = [sring.reduce(g.substitute(shift)) for g in system.equations]
    jets: dict[int, list[Poly]] = {}
    conditions: list[Poly] = []
    order_of: list[int] = []
    for j in range(k, n + 1):
        q = [_series_coefficient(g, jets, j, m, nv, f) for g in shifted]
        for w in e.left_kernel:
            c = f.reduce(sum((const(wi) * qi for wi, qi in zip(w, q)), Poly(nv)))
            if not c.is_zero():
                conditions.append(c)
                order_of.append(j)
        if j in orders:
            z = [Poly(nv) for _ in range(m)]
            for r, col in enumerate(e.pivot_cols):
                z[col] = f.reduce(sum((-const(e.block_inverse[r][s]) * q[row]
                                       for s, row in enumerate(e.pivot_rows)), Poly(nv)))
            base = d * orders.index(j)
            for c, vec in enumerate(e.kernel):
                y = Poly.var(nv, 1 + base + c)
                z = [f.reduce(zi + const(vi) * y) for zi, vi in zip(z, vec)]
            jets[j] = z
    return JetConditions(k, n, d, ring, tuple(range(d)), tuple(conditions), tuple(order_of))


def _series_coefficient(g: Poly, jets: dict[int, list[Poly]], j: int, m: int, nv: int,
                        field) -> Poly:
    """The coefficient of t^j in ``g(h(t))`` without its linear part (g is shifted to X, so
    g(0) = 0), where ``h(t) = sum_i jets[i] t^i``: the nonlinear monomials only, each a
    product of the jet series truncated at t^j."""
    total = Poly(nv)
    for exps, coeff in g.terms.items():
        degree = sum(exps[1:])
        if degree < 2:
            continue
        series = {0: Poly.const(nv, 1)}
        a_part = Poly(nv, {(exps[0],) + (0,) * (nv - 1): coeff})
        for var in range(m):
            for _ in range(exps[var + 1]):
                series = _times(series, {i: z[var] for i, z in jets.items()}, j, field)
                if not series:
                    break
            if not series:
                break
        if j in series:
            total = total + field.reduce(a_part * series[j])
    return field.reduce(total)


def _times(a: dict[int, Poly], b: dict[int, Poly], top: int, field) -> dict[int, Poly]:
    """The product of two truncated power series (degree -> coefficient), up to t^top."""
    out: dict[int, Poly] = {}
    for i, x in a.items():
        for k, y in b.items():
            if i + k <= top and not x.is_zero() and not y.is_zero():
                out[i + k] = out[i + k] + x * y if i + k in out else x * y
    return {i: field.reduce(v) for i, v in out.items() if not field.reduce(v).is_zero()}
