"""Infinitesimal rigidity for approximate coordinates (``accuracy`` in the file), by the
singular value decomposition of R(X) in doubles.

Tolerance.  The file says every coordinate is known to within ``accuracy`` = delta.  A bar
row holds coordinate differences, each off by at most 2 delta (more for derived points, by
their weights: :func:`_error_frobenius`), so the error matrix E has Frobenius norm at most
``delta F`` (``F = 2 sqrt(nnz)`` for plain points, nnz the nonzero entries of R), and by Weyl's
inequality every singular value moves by at most ``||E||_2 <= ||E||_F``.  Singular values
above ``tau = delta F + n eps sigma_max`` (the second term: rounding in the SVD)
are nonzero for every framework within the accuracy: the rank is at least the number of
them, and that is the rank reported.  Smaller singular values are consistent with zero, so
their vectors are reported as flexes and stresses; the verdicts say they hold within the
tolerance.  Guidance equations are not bounded by this argument (their rows are not
differences of coordinates); the output says so.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pipeline.rigidity.matrix import RigidityMatrix


@dataclass(frozen=True)
class NumericalFlexes:
    """``rank`` (singular values above ``tolerance``), ``trivial_flexes``, ``flexes`` and
    ``stresses`` as lists of floats, the ``singular_values`` and the ``tolerance``."""

    rank: int
    trivial_flexes: int
    flexes: list[list[float]]
    stresses: list[list[float]]
    singular_values: list[float]
    tolerance: float


def _error_frobenius(matrix: RigidityMatrix) -> float:
    """The Frobenius norm of the entry errors of R(X) per unit of accuracy: the entry of free
    point u in bar row e is ``c_u (X_p - X_q)``, and ``X_p - X_q`` (each point an affine
    combination of coordinates known to within delta) is off by at most ``delta * S_e`` with
    ``S_e`` the sum of the absolute weights of both ends (2 for two plain points).  Equation
    rows count with S_e = 2 (not a bound: the output says so)."""
    total = 0.0
    for e, row in enumerate(matrix.rows):
        weights = matrix.bar_weights[e]
        spread = float(matrix.spreads[e]) if weights is not None else 2.0
        for j in row:
            c = abs(float(weights[j // matrix.dimension])) if weights is not None else 1.0
            total += (c * spread) ** 2
    return total ** 0.5


@dataclass(frozen=True)
class NumericalRank:
    """R(X) in doubles (``matrix``, a numpy array), its ``singular_values``, the
    ``tolerance`` (module docstring) and the ``rank``: the number of singular values above
    it, a lower bound of the rank for every framework within the accuracy."""

    matrix: Any
    singular_values: Any
    tolerance: float
    rank: int


def numerical_rank(matrix: RigidityMatrix) -> NumericalRank:
    """The rank of R(X) within the stated tolerance, from the singular values alone."""
    import numpy as np

    f = matrix.field
    rows, n = len(matrix.rows), matrix.ncols
    entries = [(i, j, x) for i, row in enumerate(matrix.rows) for j, x in row.items()]
    r = np.zeros((rows, n))
    if entries:
        i, j, x = zip(*entries)
        r[np.array(i), np.array(j)] = [f.approx_value(v) for v in x]
    delta = float(matrix.accuracy or 0)
    eps = np.finfo(float).eps
    sigma = np.linalg.svd(r, compute_uv=False) if rows and n else np.zeros(0)
    tol = delta * _error_frobenius(matrix) + max(rows, n) * eps * (sigma[0] if len(sigma) else 0)
    return NumericalRank(r, sigma, float(tol), int(np.sum(sigma > tol)))


def numerical_flexes_and_stresses(matrix: RigidityMatrix,
                                  known: NumericalRank | None = None) -> NumericalFlexes:
    """Rank, nontrivial flexes and stresses of R(X) within the stated tolerance (``known``:
    :func:`numerical_rank` of ``matrix`` if it was already computed)."""
    import numpy as np

    f = matrix.field
    rows, n = len(matrix.rows), matrix.ncols
    nr = known or numerical_rank(matrix)
    r, sigma, tol, rank = nr.matrix, nr.singular_values, nr.tolerance, nr.rank
    trivial = np.array([[f.approx_value(x) for x in t] for t in matrix.trivial]).reshape(-1, n)
    q = np.linalg.qr(trivial.T)[0] if len(trivial) else np.zeros((n, 0))
    # the trivial motions that are flexes within the tolerance: the whole subspace of them,
    # the right singular vectors of R q with singular values <= tol (not basis vectors one by one)
    if q.shape[1] and rows:
        _, sq, vq = np.linalg.svd(r @ q)
        sq = np.concatenate([sq, np.zeros(q.shape[1] - len(sq))])
        t_flex = [q @ vq[j] for j in range(q.shape[1]) if sq[j] <= tol]
    else:
        t_flex = [q[:, j] for j in range(q.shape[1])]
    if rank == rows and n - rank == len(t_flex):
        # independent rows and only trivial flexes: no basis to compute (the common case of
        # an infinitesimally rigid framework without stresses; the singular values suffice)
        return NumericalFlexes(rank, len(t_flex), [], [], [float(x) for x in sigma], float(tol))
    u, _, vt = np.linalg.svd(r) if rows else (np.zeros((0, 0)), None, np.eye(n))
    null = vt[rank:].T  # n x (n - rank)
    if t_flex:
        t = np.array(t_flex).T
        null = null - t @ (t.T @ null)
    flexes: list[list[float]] = []
    if null.size:
        uu, ss, _ = np.linalg.svd(null, full_matrices=False)
        flexes = [list(map(float, uu[:, j])) for j in range(len(ss)) if ss[j] > 1e-8]
    stresses = [list(map(float, u[:, j])) for j in range(rank, rows)]
    return NumericalFlexes(rank, len(t_flex), flexes, stresses, [float(x) for x in sigma],
                           float(tol))
