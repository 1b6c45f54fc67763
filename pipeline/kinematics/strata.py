"""The rank stratification of seed 000 (L1846-L1936): the sets

    L_s = { q in V | rank J(q) < s }

of configurations where the differential DOF exceeds ``n - s``, and their kinematic tangent
cones ``C^K_q L_s``, the tangents of curves through q along which ``rank J < s``.  A curve
stays in L_s iff every s-minor ``m_ab = det J_ab`` vanishes along it, so
``K^k(L_s) = { x | there is a jet to order k with f(q(t)) = I + O(t^(k+1)) and
d^i/dt^i m_ab(q(t)) = 0 at t = 0 for i = 0..k }`` (``docs/background.md``, "Rank
stratification").

What the strata decide (``stratification_verdict``), with r = rank J(q):

- r is the largest rank J can have (every block of J lies in the cycle's motion space): the
  rank cannot rise above it, and it cannot drop near q (rank is lower semicontinuous), so q
  is not a kinematic singularity (proven).
- a component of ``C^K_q V`` (with its real points dense in it) that is not a component of
  ``K^k(L_(r+1))``: curves of V tangent to it leave L_(r+1) (the minors along them are
  analytic and not all identically zero), so the rank rises near q: a kinematic singularity
  (Definition 1, L403) -- provided those curves exist, i.e. under ``C^K V = K^kappa``.
- ``K^k(L_(r+1)) = K^k(V)`` at the highest computed order k: the seed's reading (L1886-L1888, "all
  points have (locally) maximal rank") is that the rank is constant; a cusp-like subset of V
  outside L_(r+1) would have no tangents here, so this too holds only under ``C^K V =
  K^kappa`` and the cones being stable.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from pipeline.backends.runner import CasError
from pipeline.backends.transcript import clock
from pipeline.kinematics.results import Verdict, cones_from_data


@dataclass
class RankStratum:
    """``C^K_q L_s``: the cones ``K^1(L_s) .. K^k(L_s)`` (``Cone`` objects of
    :mod:`pipeline.kinematics.cones`), the first order whose real cone is {0} (then
    ``C^K L_s = {0}``, proven), whether its highest cone equals that of V, and, for
    constraint-equation files, the complex local dimension of L_s at q."""

    below: int
    cones: list = field(default_factory=list)
    zero_order: int | None = None
    same_as_v: bool = False
    complex_local_dimension: int | None = None
    status: str = "ok"
    message: str = ""

    @property
    def real_dimension(self) -> int | None:
        return self.cones[-1].real_dimension if self.cones else None

    def to_json(self) -> dict[str, Any]:
        return {"rank_below": self.below, "status": self.status, "message": self.message,
                "cones": [c.to_json() for c in self.cones],
                "real_dimension": self.real_dimension, "zero_at_order": self.zero_order,
                "same_as_V": self.same_as_v,
                "complex_local_dimension": self.complex_local_dimension}


def _components(cone) -> frozenset:
    return frozenset(frozenset(c.equations) for c in cone.components)


def compare_with_v(stratum: RankStratum, v_cones: list) -> None:
    """Fill ``zero_order`` and ``same_as_v``: ``K^k(L_s) = K^k(V)`` at the highest computed
    order k (lower orders may differ: a straight dyad's first-order flex is in ``K^1(V)``
    but not in ``K^1(L_s)``).  The prime components are reduced standard bases
    (``option(redSB)``), so equal ideals print the same generators; ``L_s`` lies in V, so
    equal components mean equal cones."""
    stratum.zero_order = next((c.order for c in stratum.cones if c.real_dimension <= 0), None)
    if not stratum.cones or not v_cones:
        stratum.same_as_v = False
        return
    mine, theirs = stratum.cones[-1], v_cones[-1]
    stratum.same_as_v = (mine.order == theirs.order and mine.real_dimension == theirs.real_dimension
                         and _components(mine) == _components(theirs))


def leaves_stratum(s: int, v_cone, strata: list[RankStratum]) -> tuple[bool | None, str]:
    """Do curves of V through q leave ``L_s``, so that rank J >= s somewhere near q on V?
    ``(value, reason)``; both answers hold if ``C^K V = v_cone`` (the cone K^kappa).

    True: a component C of ``v_cone`` whose real points are Zariski dense in it (real
    dimension = complex dimension > 0) is not a prime component of ``K(L_s)``; C cannot lie in
    ``K(L_s)`` then (both are unions of primes, and the primes of ``K(L_s)`` lie in those of
    K(V)), so curves of V tangent to C leave ``L_s`` (the minors along them are analytic and
    not all zero).  False: ``K(L_s')`` equals ``K(V)`` at the highest order for some
    ``s' <= s`` (seed 000 L1886)."""
    if v_cone is None or v_cone.real_dimension <= 0:
        # no tangent to follow; equal cones {0} say nothing about a cusp-like V
        return None, "C^K V = {0}: there is no curve of V through q to follow"
    if any(st.same_as_v for st in strata if st.below <= s):
        t = min(st.below for st in strata if st.below <= s and st.same_as_v)
        return False, (f"K(L_{t}) (rank J < {t}) equals K(V) at the highest order: the rank "
                       f"stays below {t} (seed 000 L1886)")
    stratum = next((st for st in strata if st.below == s), None)
    if stratum is None or stratum.status != "ok" or not stratum.cones:
        return None, f"the stratum L_{s} was not computed"
    last = stratum.cones[-1]
    inside = _components(last)
    for comp in v_cone.components:
        if 0 < comp.real_dimension == comp.complex_dimension and frozenset(comp.equations) not in inside:
            return True, (f"the component V({', '.join(comp.equations)}) of C^K V (dimension "
                          f"{comp.real_dimension}) is not in K^{last.order}(L_{s}) (dimension "
                          f"{last.real_dimension}): curves of V tangent to it leave L_{s}, where "
                          f"rank J >= {s}")
    return None, f"K^{last.order}(L_{s}) contains C^K V but the cones differ: not decided"


def stratification_verdict(rank_q: int, max_rank: int, v_cone,
                           strata: list[RankStratum]) -> Verdict:
    """Kinematic singularity from the strata (module docstring).  Proven only in the
    maximal-rank case; the others (:func:`leaves_stratum` with s = r + 1) hold if
    ``C^K V = v_cone`` (not proven)."""
    if rank_q >= max_rank:
        return Verdict.decided(False, f"rank J(q) = {rank_q} is the largest possible "
                                      f"({max_rank}): near q the rank can neither rise above it "
                                      "nor drop (rank is lower semicontinuous), so the "
                                      "differential DOF is constant")
    value, why = leaves_stratum(rank_q + 1, v_cone, strata)
    return Verdict(value, False, why)


def redundancy_verdict(rank_q: int, max_rank: int, rows: int, v_cone,
                       strata: list[RankStratum]) -> tuple[Verdict, Verdict]:
    """``(overconstrained, rank deficient)``.

    Rank deficient: ``rank J < max_rank`` at every point of V near q (the constraints stay
    dependent, seed 000 L1153), i.e. V lies in ``L_max_rank``.  Overconstrained (seed 000
    L438-L448, "J is singular all the time"): ``rank J < rows`` on V near q, ``rows`` the
    number of constraint rows (6 per cycle, or the number of equations); proven when
    ``max_rank < rows`` (rank J can never reach the number of rows: the screws of a cycle
    span a motion space of dimension < 6, or there are fewer joints than rows)."""
    if rank_q >= max_rank:
        deficient = Verdict.decided(False, f"rank J(q) = {rank_q} is the largest possible rank")
    else:
        value, why = leaves_stratum(max_rank, v_cone, strata)
        deficient = Verdict(None if value is None else not value, False, why)
    if max_rank < rows:
        return Verdict.decided(True, f"rank J <= {max_rank} < {rows} rows at every q"), deficient
    return deficient, deficient


def collect_strata(res, max_rank: int, compute: Callable[[int, float], list],
                   timeout: float) -> None:
    """Append to ``res.rank_strata`` the strata ``L_s`` for s = rank J(q) + 1 .. ``max_rank``;
    ``compute(s, seconds)`` returns the back-end's cone data of ``L_s``.  Stops after the
    first stratum whose cones equal those of V (the larger ones lie between it and V) and
    after a back-end failure (recorded in the stratum)."""
    begin = clock()
    deadline = begin + timeout
    for s in range(res.rank_j + 1, max_rank + 1):
        st = RankStratum(s)
        res.rank_strata.append(st)
        try:
            st.cones = cones_from_data(compute(s, max(1.0, deadline - clock())))
        except CasError as e:
            st.status, st.message = e.kind, str(e)
            break
        compare_with_v(st, res.cones)
        res.evidence.append(f"L_{s} (rank J < {s}): K^{st.cones[-1].order}(L_{s}) has real "
                            f"dimension {st.real_dimension}"
                            + (" and equals K^k(V) at that order" if st.same_as_v else ""))
        if st.same_as_v:
            break
    res.strata_seconds = clock() - begin
