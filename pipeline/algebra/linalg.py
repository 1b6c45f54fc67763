"""Exact linear algebra over Q or Q(a) for constant matrices (entries: polynomials in the
single variable ``a``, reduced modulo its minimal polynomial).

Used for the Jacobian ``J(0)`` of a linkage: its rank, a kernel basis, a basis of the left
kernel, and an invertible pivot block, so that a linear system ``J y = b`` with a consistent
right-hand side can be solved symbolically (``pipeline/analysis/kinematic_cones.py``).

>>> from fractions import Fraction
>>> from pipeline.algebra.poly import Poly
>>> c = lambda v: Poly.const(1, v)
>>> e = echelon([[c(1), c(2)], [c(2), c(4)]], None)
>>> e.rank, e.pivot_rows, e.pivot_cols
(1, [0], [0])
>>> [[x.constant_value() for x in row] for row in e.kernel]
[[Fraction(-2, 1), Fraction(1, 1)]]
>>> [[x.constant_value() for x in row] for row in e.left_kernel]
[[Fraction(-2, 1), Fraction(1, 1)]]
"""

from __future__ import annotations

from dataclasses import dataclass

from pipeline.algebra.numberfield import NumberField, inverse
from pipeline.algebra.poly import Poly, reduce_mod_minpoly

Matrix = list[list[Poly]]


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


def _mul(a: Poly, b: Poly, field: NumberField | None) -> Poly:
    return reduce_mod_minpoly(a * b, field.minpoly if field else None)


def _rref(m: Matrix, field: NumberField | None) -> tuple[Matrix, list[int]]:
    a = [list(row) for row in m]
    rows, cols = len(a), len(a[0]) if a else 0
    pivots: list[int] = []
    r = 0
    for c in range(cols):
        piv = next((i for i in range(r, rows) if not a[i][c].is_zero()), None)
        if piv is None:
            continue
        a[r], a[piv] = a[piv], a[r]
        inv = inverse(a[r][c], field)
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


def _kernel(m: Matrix, field: NumberField | None) -> Matrix:
    cols = len(m[0]) if m else 0
    red, pivots = _rref(m, field)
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


def echelon(m: Matrix, field: NumberField | None) -> Echelon:
    """Rank, pivots, pivot-block inverse, kernel and left kernel of ``m``."""
    _, pivot_cols = _rref(m, field)
    _, pivot_rows = _rref(transpose(m), field)
    block = [[m[i][j] for j in pivot_cols] for i in pivot_rows]
    k = len(pivot_cols)
    aug = [row + [Poly.const(1, 1) if i == j else Poly(1) for j in range(k)] for i, row in enumerate(block)]
    red, _ = _rref(aug, field) if k else ([], [])
    block_inverse = [row[k:] for row in red]
    return Echelon(k, pivot_rows, pivot_cols, block_inverse, _kernel(m, field),
                   _kernel(transpose(m), field) if m else [])
