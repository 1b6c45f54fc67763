"""Exact definiteness of a symmetric matrix over Q or a real number field Q(a).

Symmetric Gaussian elimination (an LDL^T decomposition with diagonal pivots) gives the
inertia by Sylvester's law: the signs of the pivots are the signs of the eigenvalues' count.
A zero diagonal with a nonzero entry in its row and column leaves a 2 x 2 principal block
``[[0, b], [b, c]]`` of negative determinant, hence an indefinite form.  Signs in Q(a) are
exact (:meth:`~pipeline.algebra.field.NumberField.sign`).

>>> from pipeline.algebra.field import QQ
>>> from pipeline.algebra.poly import Poly
>>> c = lambda v: Poly.const(1, v)
>>> definiteness([[c(2), c(1)], [c(1), c(2)]], QQ)
'positive'
>>> definiteness([[c(1), c(2)], [c(2), c(1)]], QQ)
'indefinite'
>>> definiteness([[c(1), c(1)], [c(1), c(1)]], QQ)
'positive-semidefinite'
"""

from __future__ import annotations

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly

DEFINITENESS = ("positive", "negative", "positive-semidefinite", "negative-semidefinite",
                "indefinite", "zero")


def definiteness(matrix: list[list[Poly]], field: Field) -> str:
    """One of :data:`DEFINITENESS` for the symmetric matrix (entries field elements):
    ``positive`` / ``negative`` definite, semidefinite with a nonzero kernel, ``indefinite``
    or ``zero``."""
    a = [[field.reduce(x) for x in row] for row in matrix]
    n = len(a)
    remaining = list(range(n))
    signs: list[int] = []
    while remaining:
        pivot = next((i for i in remaining if not a[i][i].is_zero()), None)
        if pivot is None:
            if any(not a[i][j].is_zero() for i in remaining for j in remaining):
                return "indefinite"
            break
        inv = field.inverse(a[pivot][pivot])
        signs.append(field.sign(a[pivot][pivot]))
        remaining.remove(pivot)
        for i in remaining:
            if a[i][pivot].is_zero():
                continue
            f = field.reduce(a[i][pivot] * inv)
            for j in remaining:
                if not a[pivot][j].is_zero():
                    a[i][j] = field.reduce(a[i][j] - f * a[pivot][j])
    if not signs:
        return "zero"
    if all(s > 0 for s in signs):
        return "positive" if len(signs) == n else "positive-semidefinite"
    if all(s < 0 for s in signs):
        return "negative" if len(signs) == n else "negative-semidefinite"
    return "indefinite"
