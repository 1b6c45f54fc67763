"""Exact linear algebra over Q, Q(a) and Q(a)(p1..pm), the one module for it.

- :func:`echelon`: constant matrices (entries polynomials in the single variable ``a``,
  reduced modulo its minimal polynomial): rank, a kernel basis, a basis of the left kernel,
  and an invertible pivot block, so that ``J y = b`` with a consistent right-hand side can be
  solved symbolically (the Jacobian J(0) of a linkage, :mod:`pipeline.kinematics.cones`).
- :func:`rational_rank_kernel`: rank and kernel of a rational matrix by FLINT (fraction-free
  over Z, python-flint), fast enough for rigidity matrices with thousands of columns;
  :func:`rank_kernel` dispatches to it over Q and to :func:`echelon` over Q(a);
  :func:`sparse_rank` the rank of sparse rows (a Jacobian of distance equations).
- :func:`independent_rows`: a maximal independent set of rows (trivial motions, screws).
- :func:`generic_rank`: the rank over ``Q(a)(p1..pm)`` by Bareiss' fraction-free
  elimination, with :func:`exact_quotient` (linkages with symbolic parameters).

>>> from fractions import Fraction
>>> from pipeline.algebra.poly import Poly
>>> from pipeline.algebra.field import QQ
>>> c = lambda v: Poly.const(1, v)
>>> e = echelon([[c(1), c(2)], [c(2), c(4)]], QQ)
>>> e.rank, e.pivot_rows, e.pivot_cols
(1, [0], [0])
>>> [[x.constant_value() for x in row] for row in e.kernel]
[[Fraction(-2, 1), Fraction(1, 1)]]
>>> [[x.constant_value() for x in row] for row in e.left_kernel]
[[Fraction(-2, 1), Fraction(1, 1)]]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Sequence

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly

Matrix = list[list[Poly]]


def cross(a: Sequence, b: Sequence) -> list:
    """The cross product ``a x b`` of two 3-vectors of ring or field elements (not reduced).

    >>> cross([1, 0, 0], [0, 1, 0])
    [0, 0, 1]
    """
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


@dataclass
class Echelon:
    """``rank``; ``pivot_rows``/``pivot_cols`` with ``M[pivot_rows, pivot_cols]`` invertible;
    ``block_inverse`` its inverse; ``kernel`` (vectors v with M v = 0) and ``left_kernel``
    (vectors w with w M = 0) as lists of vectors."""

    rank: int
    pivot_rows: list[int]
    pivot_cols: list[int]
    block_inverse: Matrix
    kernel: Matrix
    left_kernel: Matrix


def _mul(a: Poly, b: Poly, field: Field) -> Poly:
    return field.reduce(a * b)


def _rref(m: Matrix, field: Field) -> tuple[Matrix, list[int]]:
    a = [list(row) for row in m]
    rows, cols = len(a), len(a[0]) if a else 0
    pivots: list[int] = []
    r = 0
    for c in range(cols):
        piv = next((i for i in range(r, rows) if not a[i][c].is_zero()), None)
        if piv is None:
            continue
        a[r], a[piv] = a[piv], a[r]
        inv = field.inverse(a[r][c])
        a[r] = [_mul(x, inv, field) for x in a[r]]
        for i in range(rows):
            if i != r and not a[i][c].is_zero():
                f = a[i][c]
                a[i] = [x - _mul(f, y, field) for x, y in zip(a[i], a[r])]
        pivots.append(c)
        r += 1
        if r == rows:
            break
    return a, pivots


def _kernel_of_rref(red: Matrix, pivots: list[int], cols: int) -> Matrix:
    """A kernel basis from a reduced row echelon form (one free column per vector)."""
    free = [c for c in range(cols) if c not in pivots]
    basis = []
    for f in free:
        v = [Poly(1) for _ in range(cols)]
        v[f] = Poly.const(1, 1)
        for i, p in enumerate(pivots):
            v[p] = -red[i][f]
        basis.append(v)
    return basis


def transpose(m: Matrix) -> Matrix:
    return [list(col) for col in zip(*m)] if m else []


def echelon(m: Matrix, field: Field) -> Echelon:
    """Rank, pivots, pivot-block inverse, kernel and left kernel of ``m``."""
    red_m, pivot_cols = _rref(m, field)
    red_t, pivot_rows = _rref(transpose(m), field)
    block = [[m[i][j] for j in pivot_cols] for i in pivot_rows]
    k = len(pivot_cols)
    aug = [row + [Poly.const(1, 1) if i == j else Poly(1) for j in range(k)] for i, row in enumerate(block)]
    red, _ = _rref(aug, field) if k else ([], [])
    block_inverse = [row[k:] for row in red]
    return Echelon(k, pivot_rows, pivot_cols, block_inverse,
                   _kernel_of_rref(red_m, pivot_cols, len(m[0]) if m else 0),
                   _kernel_of_rref(red_t, pivot_rows, len(m)) if m else [])


def _integer_row(values: dict[int, Fraction], ncols: int) -> list[int]:
    """A rational row (column -> value) times the lcm of its denominators, as integers: the
    same rank and kernel, for FLINT's computation over Z."""
    den = math.lcm(*(v.denominator for v in values.values())) if values else 1
    row = [0] * ncols
    for j, v in values.items():
        row[j] = int(v * den)
    return row


def rational_rank_kernel(rows: Sequence[Sequence[Fraction]], ncols: int
                         ) -> tuple[int, list[list[Fraction]]]:
    """Rank and a kernel basis (vectors v with M v = 0) of the rational matrix ``rows``
    with ``ncols`` columns.  Each row is scaled by the lcm of its denominators (which changes
    neither rank nor kernel) and FLINT computes over Z; the kernel vectors are made primitive
    integer vectors with a positive first nonzero entry.

    >>> from fractions import Fraction as F
    >>> rational_rank_kernel([[F(1), F(2)], [F(1, 2), F(1)]], 2)
    (1, [[Fraction(2, 1), Fraction(-1, 1)]])
    """
    import flint

    if not rows:
        return 0, [[Fraction(int(i == j)) for i in range(ncols)] for j in range(ncols)]
    # only the nonzero entries are scaled (a rigidity matrix row has 2d of them)
    m = flint.fmpz_mat([_integer_row({j: v for j, v in enumerate(row) if v}, ncols)
                        for row in rows])
    null, nullity = m.nullspace()
    kernel = []
    for j in range(nullity):
        v = [int(null[i, j]) for i in range(ncols)]
        g = math.gcd(*v) or 1
        first = next(x for x in v if x)
        g = -g if first < 0 else g
        kernel.append([Fraction(x // g) for x in v])
    return ncols - nullity, kernel


class RankTimeout(TimeoutError):
    """:func:`sparse_rank` did not finish before its deadline."""


#: a matrix with at most this share of nonzero entries is eliminated sparsely
SPARSE_SHARE = 0.05


def sparse_rank(rows: Sequence[dict[int, Poly]], ncols: int, field: Field,
                deadline: float | None = None) -> int:
    """The rank of a matrix given by sparse rows (column -> field element).  A sparse matrix
    (at most :data:`SPARSE_SHARE` of its entries nonzero, such as the Jacobian of a large
    framework: 4 or 6 unknowns per distance equation) by exact sparse elimination, rows with
    the fewest entries first, which checks ``deadline`` (a ``time.monotonic()`` value) and
    raises :class:`RankTimeout` once it has passed; a denser one by FLINT over Z after scaling
    each row to integers (over Q), or by exact elimination over Q(a).

    >>> from pipeline.algebra.field import QQ
    >>> one = lambda x: Poly.const(1, x)
    >>> sparse_rank([{0: one(1), 1: one(2)}, {0: one(2), 1: one(4)}, {2: one(1)}], 3, QQ)
    2
    """
    nonzero = sum(len(r) for r in rows)
    if rows and ncols and nonzero <= SPARSE_SHARE * len(rows) * ncols:
        return _sparse_elimination_rank(rows, field, deadline)
    if field.is_rational:
        import flint

        dense = [_integer_row({j: x.constant_value() for j, x in row.items()}, ncols)
                 for row in rows]
        return flint.fmpz_mat(dense).rank() if dense and ncols else 0
    zero = Poly(1)
    return len(independent_rows([[row.get(j, zero) for j in range(ncols)] for row in rows], field))


def _sparse_elimination_rank(rows: Sequence[dict[int, Poly]], field: Field,
                             deadline: float | None) -> int:
    """Gaussian elimination on dict rows: each row, reduced by the pivots found so far
    (pivot rows normalised to 1 at their pivot column), gives a new pivot at its first
    column if anything is left.  Over Q in Fractions, over Q(a) in field elements."""
    import time

    rational = field.is_rational
    if rational:
        work = [{j: x.constant_value() for j, x in r.items() if not x.is_zero()} for r in rows]
        mul, sub_, inv, is_zero = (lambda a, b: a * b), (lambda a, b: a - b), \
            (lambda a: 1 / a), (lambda a: a == 0)
    else:
        work = [{j: field.reduce(x) for j, x in r.items() if not field.is_zero(x)} for r in rows]
        mul, sub_, inv, is_zero = (lambda a, b: field.reduce(a * b)), \
            (lambda a, b: field.reduce(a - b)), field.inverse, field.is_zero
    pivots: dict[int, dict] = {}
    for k, row in enumerate(sorted(work, key=len)):
        if deadline is not None and k % 64 == 0 and time.monotonic() > deadline:
            raise RankTimeout(f"the exact rank of the {len(rows)}-row matrix did not finish "
                              f"within the time limit ({k} rows eliminated)")
        r = dict(row)
        while True:
            hit = [c for c in r if c in pivots]
            if not hit:
                break
            c = min(hit)
            f = r[c]
            for j, v in pivots[c].items():
                x = sub_(r.get(j, 0 if rational else Poly(1)), mul(f, v))
                if is_zero(x):
                    r.pop(j, None)
                else:
                    r[j] = x
        if r:
            c = min(r)
            iv = inv(r[c])
            pivots[c] = {j: mul(v, iv) for j, v in r.items()}
    return len(pivots)


def rank_kernel(m: Matrix, ncols: int, field: Field) -> tuple[int, Matrix]:
    """Rank and a kernel basis of ``m`` (entries field elements, ``ncols`` columns): by
    :func:`rational_rank_kernel` over Q, by :func:`echelon`'s elimination over Q(a)."""
    if field.is_rational:
        rank, kernel = rational_rank_kernel([[x.constant_value() for x in row] for row in m], ncols)
        return rank, [[Poly.const(1, x) for x in v] for v in kernel]
    if not m:
        return 0, [[Poly.const(1, int(i == j)) for i in range(ncols)] for j in range(ncols)]
    red, pivots = _rref(m, field)
    return len(pivots), _kernel_of_rref(red, pivots, ncols)


def independent_rows(rows: Sequence[Sequence[Poly]], field: Field) -> list[int]:
    """Indices of a maximal linearly independent subset of ``rows`` (greedy, in order),
    by exact Gaussian elimination over ``Q(a)``; entries are field elements.  Rows that are
    independent on a few of the columns are independent: a wide matrix is tried on its first
    ``4 * len(rows)`` columns first (the trivial motions of a large framework: 3 or 6 rows)."""
    if any(not x.uses_only([0]) for row in rows for x in row):
        return _independent_rows_fraction_free(rows, field)
    if rows and len(rows[0]) > 4 * len(rows):
        head = [row[:4 * len(rows)] for row in rows]
        if len(independent_rows(head, field)) == len(rows):
            return list(range(len(rows)))
    basis: list[tuple[int, list[Poly]]] = []  # (pivot column, reduced row with 1 at pivot)
    chosen = []
    for k, row in enumerate(rows):
        r = [field.reduce(x) for x in row]
        for col, b in basis:
            if not r[col].is_zero():
                f = r[col]
                r = [field.reduce(x - f * y) for x, y in zip(r, b)]
        pivot = next((j for j, x in enumerate(r) if not x.is_zero()), None)
        if pivot is None:
            continue
        inv = field.inverse(r[pivot])
        basis.append((pivot, [field.reduce(x * inv) for x in r]))
        chosen.append(k)
    return chosen


def _independent_rows_fraction_free(rows: Sequence[Sequence[Poly]],
                                    field: Field) -> list[int]:
    """:func:`independent_rows` for entries in ``Q(a)[p1..pm]`` (symbolic parameters): rows
    are taken greedily while :func:`generic_rank` grows, so the rank is the one over the
    field of rational functions ``Q(a)(p1..pm)``, i.e. for generic parameter values."""
    chosen: list[int] = []
    for k in range(len(rows)):
        if generic_rank([rows[i] for i in chosen + [k]], field) > len(chosen):
            chosen.append(k)
    return chosen


def generic_rank(rows: Sequence[Sequence[Poly]], field: Field) -> int:
    """Rank over ``Q(a)(p1..pm)`` of a matrix with entries in ``Q(a)[p1..pm]`` (variable 0
    of each Poly is ``a``), by Bareiss' fraction-free elimination: every step divides exactly
    by the previous pivot (:func:`exact_quotient`), so the entries stay minors of the matrix
    and their degrees stay bounded.  Exact: ``Q[a, p]/(minpoly)`` is an integral domain."""
    m = [[field.reduce(x) for x in row] for row in rows]
    if not m or not m[0]:
        return 0
    nrows, ncols = len(m), len(m[0])
    previous: Poly | None = None
    r = 0
    for c in range(ncols):
        pivot = next((i for i in range(r, nrows) if not m[i][c].is_zero()), None)
        if pivot is None:
            continue
        m[r], m[pivot] = m[pivot], m[r]
        for i in range(r + 1, nrows):
            for j in range(c + 1, ncols):
                x = field.reduce(m[r][c] * m[i][j] - m[i][c] * m[r][j])
                m[i][j] = x if previous is None else exact_quotient(x, previous, field)
            m[i][c] = Poly(m[i][c].nvars)
        previous = m[r][c]
        r += 1
        if r == nrows:
            break
    return r


def exact_quotient(f: Poly, g: Poly, field: Field) -> Poly:
    """``f / g`` in ``Q(a)[p1..pm]`` when g divides f (as in Bareiss' algorithm): division
    with the lexicographic order on the parameters, leading coefficients inverted in Q(a).
    Raises ``ArithmeticError`` if g does not divide f."""

    def by_monomial(p: Poly) -> dict[tuple[int, ...], Poly]:
        out: dict[tuple[int, ...], dict] = {}
        for e, c in p.terms.items():
            out.setdefault(e[1:], {})[(e[0],) + (0,) * (len(e) - 1)] = c
        return {k: Poly(p.nvars, v) for k, v in out.items()}

    gl = max(by_monomial(g))
    g_lead_inv = field.inverse(by_monomial(g)[gl].restricted(1))
    g_lead_inv = g_lead_inv.extended(g.nvars)
    quotient = Poly(f.nvars)
    rest = field.reduce(f)
    while not rest.is_zero():
        parts = by_monomial(rest)
        lead = max(parts)
        shift = tuple(a - b for a, b in zip(lead, gl))
        if any(k < 0 for k in shift):
            raise ArithmeticError("exact_quotient: the divisor does not divide")
        term = field.reduce(parts[lead] * g_lead_inv) * Poly(f.nvars, {(0,) + shift: Fraction(1)})
        quotient = quotient + term
        rest = field.reduce(rest - term * g)
    return quotient
