"""The classical higher-order analysis by power series: (k, n)-flexes, Stachel's sequence,
the classical order and Gáspár–Tarnai's (``docs/background.md``, "Classical higher-order
flexes").

Seed 001 ("Review"; a talk transcript, see ``docs/sources.md``) states the definitions.  With
the trivial motions removed (pinned points or the slice through X), a **(k, n)-flex** is a
polynomial curve ``z(t) = X + z_k t^k + ... + z_n t^n`` with ``z_k != 0`` along which every
equation vanishes to order n: ``f(z(t)) = o(t^n)``.  The **classical** n-th order flex (Stachel's
unification of Connelly, Sabitov and Tarnai) is a (1, n)-flex; Stachel's (k, n)-flexes must
moreover be irreducible (not a lower flex after a substitution ``t = s^p (a0 + a1 s + ...)``,
p > 1); Gáspár and Tarnai allow the exponents 1, 3/2, 2, ... which, with ``t = s^2``, are the
(2, 2n)-flexes in s.

Reduction.  The coefficient of t^j in ``f(z(t))`` is ``J z_j + Q_j`` with J the Jacobian at X
and Q_j a polynomial in ``z_k .. z_(j-k)``.  It vanishes iff ``W^T Q_j = 0`` (W a basis of the
left kernel of J) and ``z_j = -J^+ Q_j + N y_j`` (J^+ the inverse on a pivot block, N a kernel
basis, y_j free).  So a (k, n)-flex is a real solution ``y_k != 0, y_(k+1), .., y_(n-k)`` of
the conditions ``W^T Q_j = 0`` for j = k..n.  By the real Nullstellensatz such a solution
exists iff some coordinate of y_k is not in the real radical of the conditions (Singular,
``realJetFlexible`` in ``m2scripts/flexion_rigidity.lib``).  The answer is exact.

Irreducibility by counting (the seed's argument for the cusp): a (k', n')-flex substituted
by ``t = s^p (...)`` is a (p k', p (n' + 1) - 1)-flex.  With N(k) the largest n of a
(k, n)-flex, reducible (k, n)-flexes have ``n <= R(k) = max over p | k, p > 1 of
p (N(k/p) + 1) - 1``; so N(k) > R(k) proves the (k, N(k))-flex irreducible.  When
``N(k) <= R(k)`` the count does not decide, and the output says so.
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field
from typing import Callable

from pipeline.backends.transcript import clock
from pipeline.rigidity.jets import JetConditions, jet_conditions
from pipeline.systems.polysystem import PolySystem


@dataclass
class FlexOrders:
    """For one k: ``largest`` = N(k), the largest n of a (k, n)-flex found (None: no
    (k, k)-flex; with ``at_least`` True it is only a lower bound: the search stopped at
    ``--max-order`` or its time limit), ``irreducible`` True (proven by counting), None (not
    decided) and the ``note``."""

    k: int
    largest: int | None
    at_least: bool
    irreducible: bool | None
    note: str = ""


CLASSICAL_SCHEMA = "flexion-classical/1"


@dataclass
class ClassicalResult:
    """The classical analysis of one file: ``orders`` per k (N(k) and irreducibility), the
    classical and Gáspár–Tarnai verdicts derived from N(1) and N(2), the ``evidence`` lines
    ((k, n) -> a real flex or not) and ``status`` (``ok``, or ``not-applicable`` with the
    ``message``)."""

    file: str
    name: str
    max_order: int
    orders: list[FlexOrders]
    evidence: list[str] = dataclass_field(default_factory=list)
    seconds: float = 0.0
    status: str = "ok"
    message: str = ""

    def of(self, k: int) -> FlexOrders | None:
        return next((o for o in self.orders if o.k == k), None)

    @property
    def classical(self) -> str:
        """The classical verdict: flexible up to order N(1), rigid of order N(1) + 1."""
        return _order_verdict(self.of(1), lambda n: n,
                              "rigid of order 1 (no nontrivial first-order flex)")

    @property
    def gaspar_tarnai(self) -> str:
        """Gáspár–Tarnai: n-th order flexible iff a (2, 2n)-flex in s = sqrt(t) exists."""
        return _order_verdict(self.of(2), lambda n: n // 2,
                              "no flex with exponents 1, 3/2, 2, ...")

    @property
    def sequence(self) -> str:
        """Stachel's sequence, e.g. ``(1, 2), (2, >= 7), (3, 8)``."""
        parts = []
        for o in self.orders:
            if o.largest is None:
                parts.append(f"({o.k}, -)" if not o.at_least else f"({o.k}, ?)")
            else:
                parts.append(f"({o.k}, {'>= ' if o.at_least else ''}{o.largest})")
        return ", ".join(parts)

    schema = CLASSICAL_SCHEMA

    @property
    def outcome(self) -> str:
        """The analysis outcome (:data:`pipeline.analyses.protocol.OUTCOMES`): ``ok``, or
        ``undecided`` when the analysis does not apply (approximate coordinates)."""
        return "ok" if self.status == "ok" else "undecided"

    def to_json(self) -> dict:
        from pipeline import __version__

        return {"schema": CLASSICAL_SCHEMA, "version": __version__, "file": self.file,
                "name": self.name, "status": self.status, "outcome": self.outcome,
                "message": self.message,
                "max_order": self.max_order,
                "orders": [{"k": o.k, "largest_n": o.largest, "at_least": o.at_least,
                            "irreducible": o.irreducible, "note": o.note} for o in self.orders],
                "classical": self.classical, "gaspar_tarnai": self.gaspar_tarnai,
                "stachel_sequence": self.sequence, "evidence": self.evidence,
                "seconds": round(self.seconds, 4)}


def _order_verdict(orders: FlexOrders | None, order: Callable[[int], int], none: str) -> str:
    """"flexible of order n, rigid of order n + 1" with ``n = order(N(k))``, or what is known
    when the search stopped (``at_least``), or ``none`` when there is no (k, k)-flex."""
    if orders is None:
        return "not computed"
    if orders.largest is None:
        return "not decided" if orders.at_least else none
    n = order(orders.largest)
    if orders.at_least:
        return f"flexible of every order up to {n} (the search stopped)"
    return f"flexible of order {n}, rigid of order {n + 1}"


def reducible_bound(k: int, largest: dict[int, int | None], unbounded: set[int]) -> int | None:
    """R(k) of the module docstring: the largest n of a (k, n)-flex obtainable from a lower
    flex by a substitution; -1 if none is, None if unbounded (a lower N is only a bound)."""
    bound = -1
    for p in range(2, k + 1):
        if k % p:
            continue
        low = k // p
        if low in unbounded:
            return None
        if largest.get(low) is not None:
            bound = max(bound, p * (largest[low] + 1) - 1)
    return bound


def flexible(conds: JetConditions, timeout: float) -> bool:
    """Is there a real (k, n)-flex?  No free jet (d = 0): no.  No condition: yes.  Else
    Singular's real radical of the conditions (module docstring)."""
    from pipeline.backends.singular_forms import real_jet_flexible

    if conds.d == 0:
        return False
    if not conds.conditions:
        return True
    return real_jet_flexible(conds.ring, list(conds.conditions), conds.d, timeout)


def largest_order(system: PolySystem, k: int, max_order: int, timeout: float
                  ) -> tuple[int | None, str, list[str]]:
    """N(k) up to ``max_order``: n = k, k + 1, .. until the first n without a real
    (k, n)-flex (each n its own ring, with only the jets its conditions use: the real radical
    grows quickly with the number of variables).  Returns N(k) (None: no (k, k)-flex), why
    the search stopped before a rigid order ("" if it did not) and the evidence lines."""
    from pipeline.backends.runner import CasError

    start = clock()
    found, evidence = None, []
    for n in range(k, max_order + 1):
        left = timeout - (clock() - start)
        if left <= 0:
            return found, "the time limit", evidence
        conds = jet_conditions(system, k, n)
        try:
            ok = flexible(conds, left)
        except CasError as e:
            return found, str(e), evidence
        evidence.append(f"({k}, {n}): {len(conds.conditions)} conditions in {conds.ring.m} "
                        f"free jet coordinates -> {'a real flex' if ok else 'no real flex'}")
        if not ok:
            return found, "", evidence
        found = n
    return found, f"--max-order {max_order}", evidence


def classical_analysis(system: PolySystem, max_order: int = 8, max_k: int = 3,
                       timeout: float = 120.0, file: str = "", name: str = ""
                       ) -> ClassicalResult:
    """N(k) for k = 1..max_k (:func:`largest_order`) with the irreducibility count; the
    ``timeout`` budget is shared, each k getting an equal part of what is left.  Exact input
    only (the real radical needs exact coefficients)."""
    start = clock()
    if not system.exact:
        return ClassicalResult(file, name, max_order, [], status="not-applicable",
                               message="approximate coordinates: the power-series analysis "
                                       "is exact and needs exact coordinates")
    largest: dict[int, int | None] = {}
    unbounded: set[int] = set()
    out, evidence = [], []
    for k in range(1, max_k + 1):
        left = (timeout - (clock() - start)) / (max_k - k + 1)
        found, stopped, lines = largest_order(system, k, max_order, max(left, 0.1))
        evidence += lines
        largest[k] = found
        if stopped:
            unbounded.add(k)
        out.append(_orders_entry(k, found, bool(stopped), stopped, largest, unbounded))
    return ClassicalResult(file, name, max_order, out, evidence, clock() - start)


def _orders_entry(k: int, found: int | None, at_least: bool, stopped: str,
                  largest: dict[int, int | None], unbounded: set[int]) -> FlexOrders:
    if found is None:
        return FlexOrders(k, None, at_least, None, "no (k, k)-flex" if not at_least else
                          f"not decided: {stopped}")
    if k == 1:
        return FlexOrders(k, found, at_least, True, "k = 1: no substitution applies" +
                          (f"; the search stopped at {stopped}" if at_least else ""))
    bound = reducible_bound(k, largest, unbounded)
    stop = f"; the search stopped at {stopped}" if at_least else ""
    if bound is None:
        return FlexOrders(k, found, at_least, None, "a lower N is only a bound, so the count "
                          "does not decide irreducibility" + stop)
    if found > bound:
        return FlexOrders(k, found, at_least, True, f"substituted lower flexes reach at most "
                          f"n = {bound}" + stop)
    return FlexOrders(k, found, at_least, None, f"substituted lower flexes reach n = {bound} "
                      f">= {found}: the count does not decide irreducibility" + stop)
