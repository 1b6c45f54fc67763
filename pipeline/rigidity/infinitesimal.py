"""Infinitesimal rigidity of a framework at X, exactly over Q or Q(a)
(``docs/background.md``, "Infinitesimal and second-order rigidity").

- An infinitesimal flex is a vector v with R(X) v = 0 (:mod:`.matrix`); the trivial ones are
  the infinitesimal rigid motions (translations, rotations) that are flexes.  The nontrivial
  flexes are returned as a basis of the complement of the trivial flexes in ker R that is
  orthogonal to them: the kernel of R stacked with the trivial flexes as rows.
- A self-stress (equilibrium stress) is a vector omega with omega^T R(X) = 0.
- The framework is infinitesimally rigid iff every flex is trivial (seed 001: full rank of
  the rigidity matrix with the trivial motions removed; then X is a regular isolated solution,
  multiplicity 1).

Over Q the kernels come from FLINT (:func:`~pipeline.algebra.linalg.rational_rank_kernel`),
over Q(a) from exact elimination.  Approximate coordinates go to :mod:`.numerical`.
"""

from __future__ import annotations

from dataclasses import dataclass

from pipeline.algebra.linalg import rank_kernel, rational_rank_kernel
from pipeline.algebra.poly import Poly
from pipeline.backends.transcript import taped
from pipeline.rigidity.matrix import RigidityMatrix, Vector


@dataclass(frozen=True)
class FlexesAndStresses:
    """``rank`` of R(X); ``trivial_flexes``: the dimension of the trivial flexes; ``flexes``:
    a basis of the nontrivial flexes (vectors over the columns); ``stresses``: a basis of
    the self-stresses (vectors over the rows)."""

    rank: int
    trivial_flexes: int
    flexes: list[Vector]
    stresses: list[Vector]


@taped("rigidity.flexes_and_stresses")
def flexes_and_stresses(matrix: RigidityMatrix) -> FlexesAndStresses:
    """Rank, nontrivial flexes and self-stresses of R(X), exactly (module docstring)."""
    f, n = matrix.field, matrix.ncols
    trivial = _trivial_flexes(matrix)
    if f.is_rational:  # rank_kernel's rational path, from Fractions: no dense matrix of Polys
        rows = matrix.rational_rows()
        extra = [[x.constant_value() for x in t] for t in trivial]
        _, kernel = rational_rank_kernel(rows + extra, n)
        flexes = [[Poly.const(1, x) for x in v] for v in kernel]
        _, left = rational_rank_kernel([list(c) for c in zip(*rows)], len(rows)) \
            if rows else (0, [])
        stresses = [[Poly.const(1, x) for x in v] for v in left]
    else:
        dense = matrix.dense()
        _, flexes = rank_kernel(dense + [list(t) for t in trivial], n, f)
        transposed = [list(c) for c in zip(*dense)] if dense else []
        _, stresses = rank_kernel(transposed, len(dense), f) if dense else (0, [])
    rank = n - len(flexes) - len(trivial)
    return FlexesAndStresses(rank, len(trivial), flexes, stresses)


def _trivial_flexes(matrix: RigidityMatrix) -> list[Vector]:
    """A basis of the trivial motions that are flexes: ``sum c_j t_j`` with c in the kernel of
    the matrix whose columns are R t_j (all of them for bars alone; guidance equations may
    break the symmetry)."""
    f, t = matrix.field, matrix.trivial
    if not t:
        return []
    images = [[f.reduce(sum((x * t_j[c] for c, x in row.items()), Poly(1))) for t_j in t]
              for row in matrix.rows]
    _, coefficients = rank_kernel(images, len(t), f)
    return [[f.reduce(sum((c_j * t_j[i] for c_j, t_j in zip(c, t)), Poly(1)))
             for i in range(matrix.ncols)] for c in coefficients]
