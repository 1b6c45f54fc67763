"""Numerical evidence by homotopy continuation (phcpy): perturbation count of X, local
dimension at X, and whether a real branch passes through X.

Free functions over :class:`~pipeline.systems.floatsystem.FloatSystem`; each solve runs in a phcpy
subprocess with a time limit on every solve (:mod:`pipeline.backends.phc`), by the
total-degree homotopy in a random projective chart, so that every path is accounted for
(finite, at infinity, failed).  Every function returns a status, readable evidence lines and
the tolerances it used.

Scales (used throughout)
    ``rx = max(1, |X|_2)``; distances are ``|z - X|_2 / rx``.  The scale of equation j is
    ``s_j = max(max_a |c_a|, sum_a |c_a| |X^a|)``: the size of its coefficients or of its
    terms at X, whichever is larger, so that "perturb by eps" means a relative change of the
    equation of size eps.

Perturbation count (:func:`perturbation_count`)
    ``f_j -> f_j + eps * s_j * u_j`` for every perturbable equation, ``u_j`` random real with
    ``0.5 <= |u_j| <= 1`` (one direction per seed, the same for all eps).  The roots near a
    mu-fold point X spread to a radius ``r(eps) ~ C eps^p`` with ``1/mu <= p <= 1`` (``1/mu``
    for ``x^mu``, ``1/2`` for products like ``{x^2, y^2}``, ``p = 1`` for a simple root).

    *Cluster rule.*  Sort the finite endpoints by distance ``d_1 <= d_2 <= ...``.  ``k`` is a
    candidate if ``d_k <= R(eps) = min(0.5, 2 eps^(1/mu_max))`` and ``d_(k+1) >= gap * d_k``
    (``gap = 10``; no next endpoint counts as an infinite gap).  For one seed, the count is
    the largest ``k`` that is a candidate at every eps *and* whose radius ``d_k`` shrinks
    with an exponent ``p >= 0.5 / k`` (half the slowest rate a k-fold point may have), from a
    least-squares fit of ``log d_k`` against ``log eps``.  The largest k, not the smallest:
    a cluster can have inner gaps (``{x^4 + xy, y^4}`` has 4 roots at ``eps^(1/2)`` and 12 at
    ``eps^(1/6)`` around 0: the gap after the first 4 is a factor ~100).  The shrink test
    removes genuine other solutions that happen to lie within ``R(eps)`` (their distance
    does not depend on eps).  The count must be the same for all seeds, else ``unstable``.

    *Endpoint check.*  A finite endpoint is counted only if it solves the perturbed system:
    its scaled residual ``max_j |p_j(z)| / s_j`` is at most ``eps / 100``
    (:func:`endpoint_tolerance`: it then solves a perturbation of the same size exactly).  A rejected endpoint within
    ``R(eps)`` of X counts as a failed path near X (the count is then ``paths-failed``, not
    decided); one farther away is only reported.

    *Choice of eps.*  Default ``(1e-6, 1e-8, 1e-10)``.  Inside a cluster of radius r the
    roots are computed to relative accuracy about ``u / (mu eps)`` (u = 1.1e-16), so double
    precision resolves clusters down to eps ~ 1e-12; eps must also exceed ``1e3 * accuracy``
    of the input (smaller ones are skipped, with a note), else the error of X and of the
    coefficients is as large as the perturbation.  The catch is the radius: ``eps^(1/16)``
    is 0.42, 0.32, 0.24 for eps = 1e-6, 1e-8, 1e-10 (and no smaller than 0.1 even at 1e-16),
    so a 16-fold point of ``x^16`` type can only be separated from solutions within about
    ``3 rx`` of X by a factor-10 gap at no eps in double precision: it gives ``no-gap``, never
    a wrong count.  Typical high multiplicities in our systems are products (``p = 1/2`` to
    ``1/4``: radius 1e-5 to 3e-3 at eps = 1e-10), which separate well.  Runs without any
    candidate (usually the largest eps) are reported and left out if two runs remain.  A
    cluster that separates only at the two smallest eps (a larger candidate there and not at
    every eps, shrinking like ``eps^p`` with ``p >= 1/k``, each of its added points moving
    towards X) is counted there, with a line of evidence: the limit
    eps -> 0 is what the count means, and a cluster made of two speeds (the flexion-23
    framework: 12 roots like ``eps^(1/2)``, 12 like ``eps^(1/6)``) is not yet apart from the
    other solutions at eps = 1e-6.

Local dimension (:func:`local_dimension_test`) and real branches (:func:`real_branch_check`)
    Replace the l equations by ``r = min(l, m - 1)`` random complex combinations of the
    scaled equations, add ``m - 1 - r`` random hyperplanes through X (when l < m - 1 every
    component has dimension >= 2 and keeps dimension >= 1 through X after them), and the
    moving hyperplane ``c.(z - X) = t rx`` with a unit vector c; solve for ``t = 1e-1, 1e-2,
    1e-3``.  The finite endpoints are refined by Newton's method on the sliced system written
    in ``w = z - X`` (Taylor coefficients at X), so that the small values near X are computed
    without cancellation.

    *On V.*  The combinations vanish on V = V(f_1..f_l) but also on other curves W through X
    (for an isolated X they are all there is), so each endpoint is tested against every
    original equation.  The test is a backward error in coordinates scaled to the size of
    ``w``: with ``rho = |w|`` and the Taylor coefficients ``T_jb`` of ``f_j`` at X,
    ``eta(z) = max_j |f_j(z)| / sum_b |T_jb| rho^|b|`` (the relative residual of the
    system rescaled by ``w = rho w'``, whose coefficients are ``T_jb rho^|b|``).  A plain
    residual is useless near X (all values are tiny there), and a term-wise backward error
    ``sum_b |T_jb||w^b|`` fails for a coordinate that should be exactly 0 (``f = z3`` at
    ``z3 = 1e-21`` gives 1).  On V: ``eta <= eta_tol = 1e-10``.  Why: a refined true point has
    ``eta ~ cond * u``; measured 1e-17..1e-13 on the examples and on 8-unknown frameworks
    (slices through a tacnode included).  A point of W - V where the slice has contact order
    k with W and the equations vanish to order ``o_j`` at X has ``eta ~ t^(k - min o_j)``;
    at ``t = 0.1`` it is rejected whenever ``k - o <= 9``.  Points with
    ``1e-10 < eta < 1e-3`` are listed as "unclear" (information only).

    *Limit of double precision.*  An isolated X with ``k - o >= 10`` (or more than 2 at the
    smaller t) looks like a point of V at some t: the result is then ``not-decided`` (points
    on V for some t only); it would be wrong (``positive-dimensional``) only if it passed at
    ``t = 0.1`` as well, i.e. ``k - o >= 10``.

    *Near X.*  ``|z - X| <= near_factor * |t| * rx`` (30): on a branch with unit tangent v,
    ``|z - X| ~ |t| / |c.v|``, and ``|c.v| < 1/30`` is a rare accident for a random unit c.
    Positive-dimensional: near points on V for every t, whose nearest distance decreases
    like ``t^p`` with ``p >= 0.5`` (p = 1 for a generic hyperplane; a different component
    passing at a fixed distance gives p ~ 0).  Isolated: no near point on V for every t, and
    no failed path.  Anything else: ``not-decided``.

    *Real.*  With real c and real ``t = +-delta``: a near point on V is real if
    ``iota = |Im(z - X)| / |z - X| <= 1e-7`` and non-real if ``iota >= 1e-4`` (else
    "ambiguous").  A refined real point has ``|Im z| ~ u cond |z|``, iota <= 1e-11 measured
    (1e-8 allowed for cond up to 1e5 at delta = 1e-3); a point of a complex-only component
    has iota ~ 1 (``y = +-i x`` on ``x^2 + y^2``) or at least ~ delta (``y = +-i x^2`` on
    ``y^2 + x^4``: real tangent, non-real points), >= 1e-3 for our deltas.  A real branch
    through X crosses ``c.(z - X) = +-delta`` for all small delta of at least one sign (a cusp
    ``y^2 = x^3`` only for one), so both signs are solved.  Real flex: for the smallest deltas
    (at least two, and every delta below one that has them) a real near point on V for one
    of the signs, distances decreasing like ``delta^p``, ``p >= 0.5``; the largest delta may
    lack them, since a real branch can be a small bounded loop while complex curves always
    meet the hyperplane.  Complex only: for every delta and both signs there are near points
    on V and all are non-real (numerical evidence: no real branch crosses the slices).
"""

from __future__ import annotations

import functools
import itertools
import math
import time
from dataclasses import dataclass, field
from math import comb
from typing import Any, Callable, Sequence

import numpy as np

from pipeline.backends import phc
from pipeline.backends.runner import CasError, CasTimeout
from pipeline.systems.floatsystem import FloatPoly, FloatSystem

GAP = 10.0
PRECISION_WORDS = {"d": "double", "qd": "quad double"}
MU_MAX = 16
ETA_TOL = 1e-10
ETA_FAR = 1e-3
NEAR_FACTOR = 30.0
REAL_TOL = 1e-7
NONREAL_TOL = 1e-4
U = 1.1e-16


# --------------------------------------------------------------------------- helpers

class _Compiled:
    """A polynomial as arrays, for evaluation at many points."""

    def __init__(self, poly: FloatPoly, m: int) -> None:
        items = [(e, c) for e, c in poly.items() if c != 0]
        self.m = m
        self.exps = np.array([e for e, _ in items], dtype=int).reshape(len(items), m)
        self.coefs = np.array([c for _, c in items], dtype=complex)
        self.degrees = self.exps.sum(axis=1)

    def monomials(self, z: np.ndarray) -> np.ndarray:
        """``(n, T)`` monomial values at the rows of ``z`` (shape ``(n, m)``)."""
        return np.prod(z[:, None, :] ** self.exps[None, :, :], axis=2)

    def value(self, z: np.ndarray) -> np.ndarray:
        return self.monomials(z) @ self.coefs

    def absolute(self, z: np.ndarray) -> np.ndarray:
        """``sum_a |c_a| |z^a|`` at the rows of ``z``."""
        return np.abs(self.monomials(z)) @ np.abs(self.coefs)

    def radial(self, rho: np.ndarray) -> np.ndarray:
        """``sum_a |c_a| rho^|a|`` for each entry of ``rho``."""
        return (rho[:, None] ** self.degrees[None, :]) @ np.abs(self.coefs)

    def gradient(self, w: np.ndarray) -> np.ndarray:
        """The gradient at one point ``w`` (shape ``(m,)``)."""
        powers = w[None, :] ** self.exps
        out = np.zeros(self.m, dtype=complex)
        for k in range(self.m):
            e = self.exps[:, k]
            col = np.where(e > 0, e * w[k] ** np.maximum(e - 1, 0), 0)
            others = np.prod(np.delete(powers, k, axis=1), axis=1)
            out[k] = np.sum(self.coefs * col * others)
        return out


def taylor(poly: FloatPoly, x: np.ndarray) -> FloatPoly:
    """Coefficients of ``poly(x + w)`` as a polynomial in w.

    >>> taylor({(2,): 1 + 0j, (0,): -1 + 0j}, np.array([1 + 0j]))
    {(0,): 0j, (1,): (2+0j), (2,): (1+0j)}
    """
    out: FloatPoly = {}
    for e, c in poly.items():
        for b in itertools.product(*(range(k + 1) for k in e)):
            w = c
            for k, (ek, bk) in enumerate(zip(e, b)):
                w *= comb(ek, bk) * x[k] ** (ek - bk)
            out[b] = out.get(b, 0j) + complex(w)
    return dict(sorted(out.items(), key=lambda kv: (sum(kv[0]), kv[0])))


def equation_scales(fs: FloatSystem) -> np.ndarray:
    """``s_j = max(max |c|, sum |c| |X^a|)`` (module docstring, "Scales")."""
    x = fs.point[None, :]
    out = []
    for p in fs.polys:
        cp = _Compiled(p, fs.m)
        out.append(max(float(np.max(np.abs(cp.coefs), initial=0.0)), float(cp.absolute(x)[0])))
    return np.array(out)


def point_scale(fs: FloatSystem) -> float:
    return max(1.0, float(np.linalg.norm(fs.point)))


def relative_residual(fs: FloatSystem) -> float:
    """``max_j |f_j(X)| / s_j``."""
    return float(scaled_residuals(fs.polys, fs.m, [fs.point], equation_scales(fs))[0])


def total_degree(polys: Sequence[FloatPoly]) -> int:
    """The Bezout number ``prod_j deg f_j``: the number of paths of the total-degree homotopy.

    >>> total_degree([{(2, 0): 1 + 0j}, {(1, 1): 1 + 0j, (0, 0): -1 + 0j}])
    4
    """
    return math.prod(max((sum(e) for e, c in p.items() if c != 0), default=0) for p in polys)


def _fmt(x: float | None) -> str:
    return "-" if x is None else ("inf" if x == math.inf else f"{x:.3g}")


def _slope(xs: Sequence[float], ys: Sequence[float]) -> float | None:
    """Least-squares slope of ``log y`` against ``log x`` (None with < 2 usable points)."""
    pts = [(math.log(a), math.log(b)) for a, b in zip(xs, ys) if a > 0 and b and b > 0]
    if len(pts) < 2:
        return None
    lx, ly = np.array(pts).T
    if np.ptp(lx) == 0:
        return None
    return float(np.polyfit(lx, ly, 1)[0])


def error_status(e: Exception) -> str:
    """The status word of a failed solve: the back-end error's kind, ``bad-input`` for a
    ``ValueError`` (a system the back end refuses)."""
    return e.kind if isinstance(e, CasError) else "bad-input"


def _left(deadline: float) -> float:
    """The seconds left before ``deadline`` for the next solve; none left is a time-out."""
    left = deadline - time.perf_counter()
    if left <= 0.05:
        raise CasTimeout(phc.NAME, "the time limit was used up before this solve")
    return left


# --------------------------------------------------------------------------- (a) counting

@dataclass(frozen=True)
class PerturbationRun:
    """One perturbed solve.  ``count`` is the count chosen for the seed (None if none);
    ``candidates`` the cluster sizes with a gap at this eps; ``radius`` = ``d_count``,
    ``next_distance`` = ``d_(count+1)`` (relative to rx; inf if no further finite endpoint);
    ``failed_near``: failed paths whose last point lies within R(eps), endpoints that fail the
    endpoint check (:func:`scaled_residuals`) included; ``rejected``: finite endpoints
    that fail the endpoint check, near X or not (they are not counted); ``precision``:
    ``d`` (double), or ``qd`` for the quad-double continuation of
    :mod:`pipeline.methods.precise_count`."""

    eps: float
    seed: int
    count: int | None
    candidates: tuple[int, ...]
    radius: float | None
    next_distance: float | None
    paths: int | None
    finite: int
    infinity: int
    failed: int
    failed_near: int
    seconds: float
    rejected: int = 0
    precision: str = "d"

    def line(self) -> str:
        where = "" if self.precision == "d" else f" ({PRECISION_WORDS[self.precision]})"
        return (f"eps={self.eps:.0e}{where} seed={self.seed}: count {_fmt(self.count)}, radius "
                f"{_fmt(self.radius)}, next {_fmt(self.next_distance)}, candidates "
                f"{list(self.candidates)}; {self.paths} paths: {self.finite} finite "
                f"({self.rejected} rejected by the endpoint check), "
                f"{self.infinity} at infinity, {self.failed} failed ({self.failed_near} near X);"
                f" {self.seconds:.2f} s")


@dataclass
class PerturbationCount:
    """Result of :func:`perturbation_count`.  ``status``: ``ok``, ``unstable`` (counts differ
    between seeds or eps, or no cluster shrinks), ``no-gap`` (no separated cluster),
    ``paths-failed`` (a failed path ended near X), ``not-decided`` (no usable eps),
    ``bad-input`` or a back-end error kind (``timeout``, ``crash``, ``not-installed``...).
    ``exponents[seed]`` is the fitted p of ``radius ~ eps^p``.  ``start_points[seed]``: the
    largest eps solved and the endpoints there that passed the endpoint check (where the
    quad-double continuation starts)."""

    status: str
    count: int | None
    runs: list[PerturbationRun] = field(default_factory=list)
    exponents: dict[int, float | None] = field(default_factory=dict)
    tolerances: dict[str, float] = field(default_factory=dict)
    evidence: list[str] = field(default_factory=list)
    seconds: float = 0.0
    version: str = ""
    message: str = ""
    start_points: dict[int, tuple[float, list[np.ndarray]]] = field(default_factory=dict,
                                                                    repr=False)

    @property
    def answered(self) -> bool:
        """Whether the count found a stable cluster (status ``ok`` and a count)."""
        return self.status == "ok" and bool(self.count)

    def finish(self, started: float, status: str, message: str = "") -> PerturbationCount:
        """End the count with ``status`` and ``message`` (added to the evidence) and the time
        since ``started`` (a ``time.perf_counter()`` value); returns the count itself."""
        self.status, self.message = status, message
        if message:
            self.evidence.append(message)
        self.seconds = time.perf_counter() - started
        return self

    def plot_data(self) -> dict[str, Any] | None:
        """The solves in JSON form (``perturbation`` of a method's JSON; what
        :func:`pipeline.reports.evidence_plot.perturbation_plot` draws), or None without
        solves."""
        if not self.runs:
            return None
        finite = lambda x: None if x is None or not math.isfinite(x) else x  # noqa: E731
        return {"runs": [{"eps": r.eps, "seed": r.seed, "count": r.count,
                          "radius": finite(r.radius), "next_distance": finite(r.next_distance),
                          "precision": r.precision}
                         for r in self.runs],
                "exponents": {str(k): finite(v) for k, v in self.exponents.items()}}


def cluster_candidates(d: np.ndarray, radius_cap: float, gap: float) -> list[int]:
    """Cluster sizes k with ``d_k <= radius_cap`` and ``d_(k+1) >= gap d_k``; ``[0]`` when no
    endpoint lies within ``radius_cap``."""
    if len(d) == 0 or d[0] > radius_cap:
        return [0]
    out = []
    for k in range(1, len(d) + 1):
        nxt = d[k] if k < len(d) else math.inf
        if d[k - 1] <= radius_cap and nxt >= gap * max(d[k - 1], 1e-300):
            out.append(k)
    return out


def _largest_shrinking(runs: Sequence[tuple[float, np.ndarray, PerturbationRun]]
                       ) -> tuple[set[int], int | None, float | None]:
    """The cluster sizes that are candidates in every run, and the largest of them whose
    radius d_k shrinks with eps at least like eps^(0.5/k) (0 if 0 is common), with its
    fitted exponent; (common, None, None) if none does."""
    common = set.intersection(*(set(x[2].candidates) for x in runs)) if runs else set()
    for k in sorted(common, reverse=True):
        if k == 0:
            return common, 0, None
        p = _slope([x[0] for x in runs], [x[1][k - 1] for x in runs])
        if p is None or p >= 0.5 / k:
            return common, k, p
    return common, None, None


def _late_cluster(tail: Sequence[tuple[float, np.ndarray, PerturbationRun]], common: set[int],
                  chosen: int | None, k: int | None, p: float | None) -> bool:
    """Whether the cluster of ``k`` found at the two smallest eps (``tail``) replaces the
    count ``chosen`` of all the eps: it must be larger, not a candidate at every eps (else
    the whole run already judged it, and it did not shrink), shrink at least like the
    slowest k-fold point (p >= 1/k), and each of its points beyond the old count must move
    towards X between the two eps."""
    if k is None or p is None or (chosen is not None and k <= chosen) or k in common:
        return False
    if p < 1.0 / k:
        return False
    (_, d_big, _), (_, d_small, _) = tail
    return all(d_small[j] < d_big[j] for j in range(chosen or 0, k))


def _seed_count(seed: int, seed_runs: list[tuple[float, np.ndarray, PerturbationRun]],
                ev: list[str]) -> tuple[list, set[int], int | None, float | None]:
    """The count of one seed from its runs (one per eps): the runs used, their common
    candidates, the largest shrinking one with its exponent (:func:`_largest_shrinking`), or
    the cluster that separates only at the two smallest eps (:func:`_late_cluster`)."""
    usable = [x for x in seed_runs if x[2].candidates]
    for eps, _, run in seed_runs:
        if not run.candidates:
            ev.append(f"seed {seed}, eps={eps:.0e}: no cluster separated by a gap")
    if len(usable) < min(2, len(seed_runs)):
        usable = []
    common, chosen, p_chosen = _largest_shrinking(usable)
    tail = seed_runs[-2:]
    if len(seed_runs) > 2 and all(x[2].candidates for x in tail):
        tail_common, k_tail, p_tail = _largest_shrinking(tail)
        if _late_cluster(tail, common, chosen, k_tail, p_tail):
            ev.append(f"seed {seed}: a cluster of {k_tail} separates only at the two "
                      f"smallest eps ({tail[0][0]:.0e}, {tail[1][0]:.0e}) and shrinks "
                      f"there (exponent {_fmt(p_tail)}); the count is read there, the "
                      "limit eps -> 0 being what counts")
            return list(tail), tail_common, k_tail, p_tail
    return usable, common, chosen, p_chosen


def perturbation_count(fs: FloatSystem, epsilons: Sequence[float] = (1e-6, 1e-8, 1e-10),
                       seeds: Sequence[int] = (1, 2), timeout: float = 60.0, *,
                       gap: float = GAP, mu_max: int = MU_MAX, tasks: int = 0,
                       method: str = "projective") -> PerturbationCount:
    """Count the endpoints of the perturbed system that converge to X (module docstring).

    ``timeout`` bounds all the solves together (each gets what is left).  Long on purpose: the decision (a count stable
    over every eps and seed, with its shrink exponent) reads the runs of all the seeds
    together; each solve is :func:`_perturbed_run`.
    """
    start = time.perf_counter()
    m, rx = fs.m, point_scale(fs)
    scales = equation_scales(fs)
    res_x = relative_residual(fs)
    eps_min = 1e3 * fs.accuracy
    tol = {"gap": gap, "mu_max": float(mu_max), "eps_min": eps_min, "residual_X": res_x,
           "shrink_exponent_min_times_count": 0.5, "point_scale_rx": rx}
    result = PerturbationCount("ok", None, tolerances=tol)
    ev = result.evidence
    ev.append(f"X: relative residual {res_x:.2g}; rx = {rx:.3g}; distances are |z - X|/rx")
    ev.append(f"perturbation f_j + eps*s_j*u_j on {sum(fs.perturbable)} of {len(fs.polys)} "
              f"equations, u_j random real, 0.5 <= |u_j| <= 1; cluster: d_k <= R(eps) = "
              f"min(0.5, 2 eps^(1/{mu_max})), gap d_(k+1)/d_k >= {gap:g}, largest k that "
              "shrinks with exponent >= 0.5/k")

    done = functools.partial(result.finish, start)
    if len(fs.polys) != m:
        return done("bad-input", f"the perturbation count needs a square system "
                    f"({len(fs.polys)} equations, {m} unknowns)")
    eps_used = sorted((e for e in epsilons if e >= eps_min), reverse=True)
    skipped = [e for e in epsilons if e < eps_min]
    if skipped:
        ev.append(f"skipped eps {', '.join(f'{e:.0e}' for e in skipped)}: below 1e3 x input "
                  f"accuracy {fs.accuracy:.1g}")
    if not eps_used:
        return done("not-decided", "no eps above 1e3 x the input accuracy")

    per_seed: dict[int, int | None] = {}
    for seed in seeds:
        u = perturbation_directions(seed, len(fs.polys))
        seed_runs: list[tuple[float, np.ndarray, PerturbationRun]] = []
        for eps in eps_used:
            try:
                d, run, result.version, good = _perturbed_run(fs, eps, seed, scales, u,
                                                              start + timeout, gap, mu_max,
                                                              tasks, method)
            except (CasError, ValueError) as e:
                return done(error_status(e), f"eps={eps:.0e} seed={seed}: {e}")
            seed_runs.append((eps, d, run))
            if seed not in result.start_points:
                result.start_points[seed] = (eps, good)
        failure = judge_seed(result, seed, seed_runs, per_seed)
        if failure:
            return done(*failure)
    return conclude(result, per_seed, done)


def perturbation_directions(seed: int, n: int) -> np.ndarray:
    """The perturbation directions ``u_j`` of a seed: random real, ``1/2 <= |u_j| <= 1``."""
    rng = np.random.default_rng(seed)
    return rng.uniform(0.5, 1.0, n) * rng.choice([-1.0, 1.0], n)


def judge_seed(result: PerturbationCount, seed: int,
               seed_runs: list[tuple[float, np.ndarray, PerturbationRun]],
               per_seed: dict[int, int | None]) -> tuple[str, str] | None:
    """Read one seed's count from its runs (:func:`_seed_count`), record the runs in
    ``result`` and the count in ``per_seed``; the failing status and message if the seed has
    no count (``no-gap``, ``unstable``), else None."""
    ev = result.evidence
    usable, common, chosen, p_chosen = _seed_count(seed, seed_runs, ev)
    per_seed[seed] = chosen
    result.exponents[seed] = p_chosen
    for eps, d, run in seed_runs:
        k = chosen
        radius = float(d[k - 1]) if k else None
        nxt = None if k is None else (float(d[k]) if k < len(d) else math.inf)
        result.runs.append(PerturbationRun(eps, seed, k, run.candidates, radius, nxt,
                                           run.paths, run.finite, run.infinity, run.failed,
                                           run.failed_near, run.seconds, run.rejected,
                                           run.precision))
    if not usable:
        status = "no-gap"
    elif chosen is None:
        status = "unstable"
    else:
        return None
    ev.extend(run.line() for run in result.runs if run.seed == seed)
    return status, f"seed {seed}: " + {
        "no-gap": "no cluster around X is separated by a gap at enough eps",
        "unstable": "the cluster sizes differ between eps, or none shrinks with eps "
                    f"(common candidates {sorted(common)})"}[status]


def conclude(result: PerturbationCount, per_seed: dict[int, int | None],
             done: Callable[..., PerturbationCount]) -> PerturbationCount:
    """The count of every seed together (``per_seed``, each seed judged by
    :func:`judge_seed`): equal counts and no failed path near X give ``ok``; ``done(status,
    message)`` ends the result."""
    ev = result.evidence
    ev.extend(run.line() for run in result.runs)
    for seed, p in result.exponents.items():
        k = per_seed[seed]
        if k:
            ev.append(f"seed {seed}: count {k}, radius ~ eps^{_fmt(p)} "
                      f"(a {k}-fold point allows 1/{k} <= p <= 1)")
    counts = set(per_seed.values())
    if len(counts) != 1:
        return done("unstable", f"counts differ between seeds: {per_seed}")
    result.count = counts.pop()
    if any(run.failed_near for run in result.runs):
        return done("paths-failed", "some failed paths, or endpoints that fail the endpoint "
                    "check, ended within R(eps) of X: the count may be too low")
    failed_total = sum(run.failed for run in result.runs)
    if failed_total:
        ev.append(f"{failed_total} paths failed away from X (they do not affect the count)")
    rejected = sum(run.rejected for run in result.runs)
    ev.append(f"endpoint check: every counted endpoint solves its perturbed system with scaled "
              f"residual max_j |p_j(z)|/s_j <= eps/100; {rejected} endpoint(s) away from X "
              "failed it")
    if result.count == 0:
        ev.append("no endpoint converges to X: X is not an isolated solution of the system")
    return done("ok")


def _perturbed_run(fs: FloatSystem, eps: float, seed: int, scales: np.ndarray, u: np.ndarray,
                   deadline: float, gap: float, mu_max: int, tasks: int, method: str
                   ) -> tuple[np.ndarray, PerturbationRun, str, list[np.ndarray]]:
    """Solve ``f_j + eps * s_j * u_j = 0`` (the perturbable equations only) and return the
    sorted distances |z - X| / rx of the finite endpoints, the run (cluster candidates within
    R(eps) = min(0.5, 2 eps^(1/mu_max)), path counts), the back-end version and the finite
    endpoints that pass the endpoint check."""
    m, rx = fs.m, point_scale(fs)
    polys = []
    for j, p in enumerate(fs.polys):
        q = dict(p)
        if fs.perturbable[j]:
            key = (0,) * m
            q[key] = q.get(key, 0j) + eps * scales[j] * u[j]
        polys.append(q)
    r = phc.solve(polys, m, timeout=_left(deadline), seed=seed, tasks=tasks, method=method)
    cap = min(0.5, 2 * eps ** (1 / mu_max))
    kinds = r.kinds(rx)
    finite = r.finite(rx)
    distances = np.array([np.linalg.norm(e.z - fs.point) / rx for e in finite])
    residuals = scaled_residuals(polys, m, [e.z for e in finite], scales)
    good = residuals <= endpoint_tolerance(eps)
    d = np.sort(distances[good])
    failed_near = sum(1 for e in r.endpoints if e.kind(rx) == "failed" and (
        not np.all(np.isfinite(e.z)) or np.linalg.norm(e.z - fs.point) / rx <= cap))
    failed_near += int(np.sum(~good & (distances <= cap)))
    run = PerturbationRun(eps, seed, None, tuple(cluster_candidates(d, cap, gap)), None, None,
                          r.paths, kinds["finite"], kinds["infinity"], kinds["failed"],
                          failed_near, r.seconds, int(np.sum(~good)))
    return d, run, r.version, [e.z for e, ok in zip(finite, good) if ok]


def endpoint_tolerance(eps: float) -> float:
    """The largest scaled residual of an endpoint that is counted: ``eps / 100``.  An endpoint
    with ``|p_j(z)| <= eps s_j / 100`` for every j is an exact root of the system whose
    constants differ from the perturbed ones by at most ``eps s_j / 100``: of the perturbation
    with ``u_j`` moved by at most 2 % (``|u_j| >= 1/2``), so counting it keeps the count that of
    a perturbation of size eps.  A refined endpoint has a residual near ``u s_j`` (u the unit
    roundoff), orders of magnitude below."""
    return eps / 100


def scaled_residuals(polys: Sequence[FloatPoly], m: int, points: Sequence[np.ndarray],
                     scales: np.ndarray) -> np.ndarray:
    """``max_j |p_j(z)| / s_j`` for each point z: the residual of the system ``polys`` scaled
    by the equation scales ``s_j`` (:func:`equation_scales`, module docstring); at X, of the
    unperturbed system, it is :func:`relative_residual`; at endpoints, the endpoint check.

    >>> p = [{(2,): 1 + 0j, (0,): -1 + 0j}]          # z^2 - 1
    >>> [float(e) for e in scaled_residuals(p, 1, [np.array([1.0 + 0j]),
    ...                                             np.array([1.5 + 0j])], np.array([2.0]))]
    [0.0, 0.625]
    """
    if not points:
        return np.zeros(0)
    z = np.array(points, dtype=complex).reshape(len(points), m)
    out = np.zeros(len(points))
    for p, sj in zip(polys, scales):
        out = np.maximum(out, np.abs(_Compiled(p, m).value(z)) / max(float(sj), 1e-300))
    return out


# --------------------------------------------------------------------------- (b), (c) slices

@dataclass(frozen=True)
class SliceRun:
    """One solve of the sliced system at ``c.(z - X) = t rx``.

    ``on_v``: finite endpoints with eta <= eta_tol; ``unclear``: eta_tol < eta < ETA_FAR;
    ``near``/``near_unclear``: those within ``near_factor |t|`` of X; ``nearest``: distance
    (relative to rx) of the nearest near point on V and its ``eta``; for real slices also
    the real / non-real / ambiguous near points on V and the nearest real one.
    """

    t: float
    paths: int | None
    finite: int
    infinity: int
    failed: int
    on_v: int
    unclear: int
    near: int
    near_unclear: int
    nearest: float | None
    nearest_eta: float | None
    seconds: float
    real: int = 0
    nonreal: int = 0
    ambiguous: int = 0
    nearest_real: float | None = None
    min_iota: float | None = None

    def line(self, real: bool = False) -> str:
        s = (f"t={self.t:+.0e}: {self.paths} paths ({self.finite} finite, {self.infinity} at "
             f"infinity, {self.failed} failed), {self.on_v} on V, {self.near} near X "
             f"(nearest {_fmt(self.nearest)}, eta {_fmt(self.nearest_eta)}, d/|t| "
             f"{_fmt(None if self.nearest is None else self.nearest / abs(self.t))}), "
             f"{self.near_unclear} unclear near X")
        if real:
            s += (f"; near on V: {self.real} real, {self.nonreal} non-real, {self.ambiguous} "
                  f"ambiguous, min |Im|/|z-X| {_fmt(self.min_iota)}")
        return s + f"; {self.seconds:.2f} s"


@dataclass
class SliceResult:
    """Result of :func:`local_dimension_test` (status ``positive-dimensional``, ``isolated``,
    ``not-decided``) or :func:`real_branch_check` (``real-flex``, ``complex-only``,
    ``not-decided``), or ``bad-input`` / a back-end error kind."""

    status: str
    runs: list[SliceRun] = field(default_factory=list)
    exponent: float | None = None
    tolerances: dict[str, float] = field(default_factory=dict)
    evidence: list[str] = field(default_factory=list)
    seconds: float = 0.0
    version: str = ""
    message: str = ""


class _Slicer:
    """The sliced square system of (b)/(c) in two forms: in z for PHCpack, and as Taylor
    expansions in ``w = z - X`` for refinement and membership (module docstring)."""

    def __init__(self, fs: FloatSystem, c: np.ndarray, rng: np.random.Generator) -> None:
        m, x = fs.m, fs.point
        self.m, self.x, self.rx = m, x, point_scale(fs)
        scales = equation_scales(fs)
        keep = [j for j in range(len(fs.polys)) if scales[j] > 0]
        polys = [{e: v / scales[j] for e, v in fs.polys[j].items()} for j in keep]
        tay = [taylor(p, x) for p in polys]
        self.members = [_Compiled(t, m) for t in tay]
        l = len(polys)
        r = min(l, m - 1)
        self.fixed_z: list[FloatPoly] = []
        fixed_w: list[FloatPoly] = []
        for _ in range(r):
            a = rng.normal(size=l) + 1j * rng.normal(size=l)
            a /= np.linalg.norm(a)
            self.fixed_z.append(_combine(a, polys))
            fixed_w.append(_combine(a, tay))
        self.extra = []
        for _ in range(m - 1 - r):
            v = rng.normal(size=m) + 1j * rng.normal(size=m)
            v /= np.linalg.norm(v)
            self.extra.append(v)
            self.fixed_z.append(_hyperplane(v, x))
        self.fixed_w = [_Compiled(q, m) for q in fixed_w]
        self.c = c
        self.description = (f"{r} random combinations of the {l} scaled equations, "
                            f"{m - 1 - r} random hyperplanes through X, and c.(z - X) = t*rx")

    def system(self, t: float) -> list[FloatPoly]:
        h = _hyperplane(self.c, self.x)
        key = (0,) * self.m
        h[key] = h.get(key, 0j) - t * self.rx
        return self.fixed_z + [h]

    def _residual(self, w: np.ndarray, t: float) -> np.ndarray:
        vals = [q.value(w[None, :])[0] for q in self.fixed_w]
        vals += [np.dot(v, w) for v in self.extra]
        vals.append(np.dot(self.c, w) - t * self.rx)
        return np.array(vals)

    def refine(self, w: np.ndarray, t: float, steps: int = 8) -> np.ndarray:
        """Newton's method on the sliced system in w (Taylor form, so that values near X are
        computed without cancellation); returns the iterate with the smallest residual."""
        best, best_res = w, np.linalg.norm(self._residual(w, t))
        for _ in range(steps):
            jac = np.array([q.gradient(w) for q in self.fixed_w] + self.extra + [self.c])
            try:
                step = np.linalg.solve(jac, -self._residual(w, t))
            except np.linalg.LinAlgError:
                break
            if not np.all(np.isfinite(step)):
                break
            w = w + step
            res = np.linalg.norm(self._residual(w, t))
            if res < best_res:
                best, best_res = w, res
            if np.linalg.norm(step) <= 4 * U * np.linalg.norm(w):
                break
        return best

    def eta(self, w: np.ndarray) -> float:
        """``max_j |f_j(X + w)| / sum_b |T_jb| rho^|b|`` with ``rho = |w|`` (membership)."""
        rho = np.array([max(float(np.linalg.norm(w)), 1e-300)])
        out = 0.0
        for q in self.members:
            den = q.radial(rho)[0]
            num = abs(q.value(w[None, :])[0])
            out = max(out, num / den if den > 0 else (0.0 if num == 0 else math.inf))
        return out


def _combine(a: np.ndarray, polys: Sequence[FloatPoly]) -> FloatPoly:
    q: FloatPoly = {}
    for aj, p in zip(a, polys):
        for e, v in p.items():
            q[e] = q.get(e, 0j) + aj * v
    return q


def _hyperplane(vec: np.ndarray, x: np.ndarray) -> FloatPoly:
    """``vec.(z - x)``."""
    m = len(x)
    h: FloatPoly = {}
    for k in range(m):
        e = [0] * m
        e[k] = 1
        h[tuple(e)] = complex(vec[k])
    h[(0,) * m] = complex(-np.dot(vec, x))
    return h


def _run_slices(fs: FloatSystem, ts: Sequence[float], c: np.ndarray, seed: int,
                timeout: float, tasks: int, near_factor: float, eta_tol: float,
                result: SliceResult, real: bool) -> bool:
    """Solve the sliced system for every t (``timeout`` bounds them together); append rows
    to ``result``; False on error."""
    deadline = time.perf_counter() + timeout
    rng = np.random.default_rng(seed)
    rx = point_scale(fs)
    slicer = _Slicer(fs, c, rng)
    result.evidence.append(slicer.description + f" (seed {seed}); endpoints refined by "
                           "Newton in z - X")
    for t in ts:
        try:
            r = phc.solve(slicer.system(t), fs.m, timeout=_left(deadline), seed=seed, tasks=tasks)
        except (CasError, ValueError) as e:
            result.status, result.message = error_status(e), f"t={t:+.0e}: {e}"
            result.evidence.append(result.message)
            return False
        result.version = r.version
        kinds = r.kinds(rx)
        ws = [slicer.refine(e.z - fs.point, t) for e in r.finite(rx)]
        eta = np.array([slicer.eta(w) for w in ws])
        d = np.array([np.linalg.norm(w) / rx for w in ws])
        on = eta <= eta_tol
        unclear = (eta > eta_tol) & (eta < ETA_FAR)
        close = d <= near_factor * abs(t)
        near, near_unclear = on & close, unclear & close
        nearest = nearest_eta = None
        if near.any():
            i = int(np.argmin(np.where(near, d, np.inf)))
            nearest, nearest_eta = float(d[i]), float(eta[i])
        extra = {}
        if real:
            iota = np.array([np.linalg.norm(w.imag) / max(np.linalg.norm(w), 1e-300)
                             for w in ws])
            isreal = near & (iota <= REAL_TOL)
            nonreal = near & (iota >= NONREAL_TOL)
            extra = {"real": int(isreal.sum()), "nonreal": int(nonreal.sum()),
                     "ambiguous": int((near & ~isreal & ~nonreal).sum()),
                     "nearest_real": float(d[isreal].min()) if isreal.any() else None,
                     "min_iota": float(iota[near].min()) if near.any() else None}
        result.runs.append(SliceRun(t, r.paths, kinds["finite"], kinds["infinity"],
                                    kinds["failed"], int(on.sum()), int(unclear.sum()),
                                    int(near.sum()), int(near_unclear.sum()), nearest,
                                    nearest_eta, r.seconds, **extra))
    return True


def _prepare(fs: FloatSystem, result: SliceResult, name: str) -> bool:
    res_x = relative_residual(fs)
    result.tolerances["residual_X"] = res_x
    result.evidence.append(f"X: relative residual {res_x:.2g}; rx = {point_scale(fs):.3g}")
    if fs.m < 1 or not fs.polys:
        result.status, result.message = "bad-input", f"{name}: no equations or no unknowns"
    elif res_x > max(1e-8, 1e3 * fs.accuracy):
        result.status = "not-decided"
        result.message = f"X does not satisfy the equations (relative residual {res_x:.2g})"
    else:
        return True
    result.evidence.append(result.message)
    return False


def local_dimension_test(fs: FloatSystem, ts: Sequence[float] = (1e-1, 1e-2, 1e-3),
                         seed: int = 1, timeout: float = 60.0, *,
                         near_factor: float = NEAR_FACTOR, eta_tol: float = ETA_TOL,
                         tasks: int = 0) -> SliceResult:
    """Decide numerically whether X lies on a component of positive dimension (over C):
    intersect V with ``c.(z - X) = t rx`` (random complex unit c) for the given t and look
    for points of V that approach X as t -> 0 (module docstring)."""
    start = time.perf_counter()
    result = SliceResult("not-decided", tolerances={
        "eta_tol": eta_tol, "eta_far": ETA_FAR, "near_factor": near_factor,
        "exponent_min": 0.5})
    if not _prepare(fs, result, "local dimension"):
        result.seconds = time.perf_counter() - start
        return result
    rng = np.random.default_rng(seed + 1000)
    c = rng.normal(size=fs.m) + 1j * rng.normal(size=fs.m)
    c /= np.linalg.norm(c)
    ts = sorted((abs(t) for t in ts), reverse=True)
    if _run_slices(fs, ts, c, seed, timeout, tasks, near_factor, eta_tol, result, False):
        runs = result.runs
        result.evidence.extend(r.line() for r in runs)
        result.exponent = _slope([r.t for r in runs], [r.nearest for r in runs])
        all_near = all(r.near for r in runs)
        if all_near and (result.exponent is None or result.exponent >= 0.5):
            result.status = "positive-dimensional"
            result.message = (f"points of V at distance ~ t^{_fmt(result.exponent)} from X "
                              f"for every t: X lies on a component of dimension >= 1 over C")
        elif not any(r.near or r.failed for r in runs):
            result.status = "isolated"
            result.message = ("no point of V within near_factor*t of X for any t: X is "
                              "isolated (over C)")
        else:
            result.message = ("no decision: points of V near X for some t only, unclear "
                              "backward errors, failed paths or distances not decreasing")
        result.evidence.append(result.message)
    result.seconds = time.perf_counter() - start
    return result


def real_branch_check(fs: FloatSystem, deltas: Sequence[float] = (1e-1, 1e-2, 1e-3),
                      seed: int = 1, timeout: float = 60.0, *,
                      near_factor: float = NEAR_FACTOR, eta_tol: float = ETA_TOL,
                      tasks: int = 0) -> SliceResult:
    """Decide whether a REAL branch of V passes through the real point X: slice with a random
    real hyperplane ``c.(z - X) = +-delta rx`` and classify the near points of V as real or
    non-real (module docstring, "Real")."""
    start = time.perf_counter()
    result = SliceResult("not-decided", tolerances={
        "eta_tol": eta_tol, "eta_far": ETA_FAR, "near_factor": near_factor,
        "real_tol": REAL_TOL, "nonreal_tol": NONREAL_TOL, "exponent_min": 0.5})
    if not _prepare(fs, result, "real branch"):
        result.seconds = time.perf_counter() - start
        return result
    rx = point_scale(fs)
    if np.linalg.norm(fs.point.imag) > max(1e-12, 10 * fs.accuracy) * rx:
        result.message = "X is not real"
    elif any(abs(v.imag) > 1e-14 * abs(v) for p in fs.polys for v in p.values()):
        result.message = "the equations have non-real coefficients"
    if result.message:
        result.evidence.append(result.message)
        result.seconds = time.perf_counter() - start
        return result
    rng = np.random.default_rng(seed + 2000)
    c = rng.normal(size=fs.m)
    c /= np.linalg.norm(c)
    ds = sorted((abs(t) for t in deltas), reverse=True)
    ts = [s * d for d in ds for s in (1.0, -1.0)]
    if _run_slices(fs, ts, c, seed, timeout, tasks, near_factor, eta_tol, result, True):
        result.evidence.extend(r.line(real=True) for r in result.runs)
        _real_branch_verdict(result, ds)
        result.evidence.append(result.message)
    result.seconds = time.perf_counter() - start
    return result


def _real_branch_verdict(result: SliceResult, ds: list[float]) -> None:
    """``real-flex`` when the nearest real points of V approach X like delta^p (p >= 0.5) for
    the smallest deltas; ``complex-only`` when every near point of V is non-real; else
    ``not-decided`` with the reason (sets status, exponent and message)."""
    runs = result.runs
    by_delta = [(d, [r for r in runs if abs(r.t) == d]) for d in ds]
    real_at = [min((r.nearest_real for r in rs if r.nearest_real is not None),
                   default=None) for _, rs in by_delta]
    # the deltas with real points must include the smallest ones (a real branch may end
    # before the largest delta: real curves are bounded, complex ones are not)
    j = len(ds)
    while j > 0 and real_at[j - 1] is not None:
        j -= 1
    suffix = list(zip(ds[j:], real_at[j:]))
    if len(suffix) >= min(2, len(ds)):
        result.exponent = _slope([a for a, _ in suffix], [b for _, b in suffix])
        if result.exponent is None or result.exponent >= 0.5:
            result.status = "real-flex"
            missing = [f"{a:.0e}" for a in ds[:j]]
            result.message = (
                f"real points of V at distance ~ delta^{_fmt(result.exponent)} from X for "
                f"delta = {', '.join(f'{a:.0e}' for a, _ in suffix)}: a real branch of V "
                "passes through X" + (f" (no real point near X at delta = "
                                      f"{', '.join(missing)})" if missing else ""))
    elif (all(r.near and r.nonreal == r.near for r in runs)
          and not any(r.failed for r in runs)):
        result.exponent = _slope([abs(r.t) for r in runs], [r.nearest for r in runs])
        result.status = "complex-only"
        result.message = ("for every delta and both signs the points of V near X are all "
                          "non-real: X lies on a complex component, but no real branch "
                          "through X was found")
    if result.status == "not-decided":
        result.message = ("no decision: real points not for the smallest deltas, ambiguous "
                          "imaginary parts, failed paths" if any(r.near for r in runs) else
                          "no decision: no point of V near X (X looks isolated)")
