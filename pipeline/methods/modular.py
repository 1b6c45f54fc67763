"""The modular count: an upper bound on the multiplicity of X from two Groebner bases over a
prime field, exact for all but finitely many primes (``docs/background.md``, "Modular
count").

For a prime p and a linear form l = sum_i c_i (z_i - X_i) with random c_i in F_p, let
``D = dim F_p[z]/I`` and ``D' = dim F_p[z, s]/(I + (1 - s*l))`` (Rabinowitsch: the second
quotient is ``F_p[z]/I`` localised at l, whose dimension is the sum of the multiplicities of
the zeros off the hyperplane l = 0).  Then

    mu(X) <= mu_p(X mod p) <= D - D',

the first inequality because the multiplicity can only grow under reduction modulo p (the
completed local algebra at X over Z_(p) is finite over the p-adic integers; its generic rank
is at least mu(X) and at most the dimension of its special fibre), the second because
D - D' is the sum of the multiplicities of the zeros mod p on the hyperplane, X among them.  Both are
equalities unless p is one of finitely many unlucky primes or l vanishes at another zero.
So a bound of 1 is the multiplicity (X is a zero), which the Jacobian at X mod p (of full
rank exactly when mu_p = 1) confirms independently of msolve; a larger bound is given as the
multiplicity only when a second draw (another prime, another l) gives the same bound, and
the evidence says that equality then rests on the two draws not both being unlucky: it is
not certified.  The primes and forms are fixed (reproducible runs), so a system built to make
both unlucky (a zero at distance p_1 p_2 from X) would fool it; `local` is the check.

Groebner bases by msolve's F4 (:mod:`pipeline.backends.msolve`).  Framework systems carry a
dense slice of the trivial motions; it is replaced by a coordinate slice (z_j = X_j for
coordinates j on which the trivial motions are independent), which is also transversal to the
orbit of X, so the local algebra is the same (``docs/background.md``, "Henneberg peel",
step (3) on slices), and the Groebner bases are much cheaper (``docs/backends.md``,
"msolve").  Over a number field Q(a) the reduction is modulo a prime of degree 1: a -> r for
a simple root r of the minimal polynomial mod p (primes without one are skipped).
"""

from __future__ import annotations

import random
import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Iterator

from pipeline.algebra.poly import Poly
from pipeline.backends import msolve
from pipeline.backends.runner import CasError
from pipeline.methods.common import APPROXIMATE, failed, not_applicable
from pipeline.methods.results import MethodResult
from pipeline.systems.polysystem import PolySystem

METHOD = "modular"
#: the first primes tried for the draws (the largest below 2^31, which msolve accepts); after
#: them come the next smaller primes, up to :data:`MAX_PRIMES` in all (over Q(a) about half of
#: the primes or more have no simple root of the minimal polynomial and are skipped)
PRIMES = (2147483647, 2147483629, 2147483587, 2147483579, 2147483563, 2147483549)
MAX_PRIMES = 200
DRAWS = 2


@dataclass(frozen=True)
class ReducedSystem:
    """The system modulo a prime, after the coordinate slice: equations over F_p in unknowns
    ``y_1..y_n`` (exponent tuple -> coefficient in 1..p-1), the point X mod p, the prime,
    the image ``r`` of the field generator (``None`` over Q) and the original unknowns fixed
    at X (indices from 0)."""

    equations: tuple[dict[tuple[int, ...], int], ...]
    point: tuple[int, ...]
    prime: int
    root: int | None
    pinned: tuple[int, ...]


def candidate_primes() -> Iterator[int]:
    """:data:`PRIMES`, then the next smaller primes, :data:`MAX_PRIMES` in all.

    >>> list(candidate_primes())[6:8]
    [2147483543, 2147483497]
    """
    import flint

    yield from PRIMES
    n, count = PRIMES[-1] - 2, len(PRIMES)
    while count < MAX_PRIMES:
        if flint.fmpz(n).is_prime():
            yield n
            count += 1
        n -= 2


def reduce_modulo(system: PolySystem, p: int) -> ReducedSystem | None:
    """``system`` modulo the prime p (over Q(a): modulo a prime of degree 1 over p, a -> r
    for the smallest simple root r of the minimal polynomial mod p), with its slice of the
    trivial motions replaced by ``z_j = X_j`` for the pivot columns j of the slice's
    coefficient matrix mod p; ``None`` when p is not good for the system (it divides a
    denominator, the minimal polynomial has no simple root mod p, the slice's motions lose
    rank mod p, or an equation vanishes).

    The slice equations are ``sum_i t_i (z_i - X_i) = 0`` for a basis t of the trivial
    motions at X (``pipeline.frameworks.system``); fixing coordinates J is transversal to
    the orbit exactly when the motions restricted to J are independent.  Their minor is
    nonzero mod p, so it is nonzero in the field: transversal over Q or Q(a).
    """
    root = None if system.field.is_rational else _simple_root(system.field.minpoly, p)
    if root is False:
        return None
    try:
        point = [_value(x, p, root) for x in system.point]
        k = system.slice_equations
        body = system.equations[: len(system.equations) - k]
        rows = [[_value(_coefficient(f, i + 1), p, root) for i in range(system.m)]
                for f in system.equations[len(body):]]
        pinned = _pivot_columns(rows, system.m, p)
        if len(pinned) < len(rows):  # the motions lose rank mod p: no transversal slice
            return None
        free = [i for i in range(system.m) if i not in pinned]
        equations = []
        for f in body:
            g: dict[tuple[int, ...], int] = {}
            for e, c in f.terms.items():
                v = _scalar(c, e[0], p, root)
                for j in pinned:
                    v = v * pow(point[j], e[j + 1], p) % p
                key = tuple(e[i + 1] for i in free)
                g[key] = (g.get(key, 0) + v) % p
            g = {e: c for e, c in g.items() if c}
            if not g:
                return None
            equations.append(g)
    except ZeroDivisionError:
        return None
    return ReducedSystem(tuple(equations), tuple(point[i] for i in free), p, root,
                         tuple(pinned))


def jacobian_rank_mod_p(s: ReducedSystem) -> int:
    """The rank over F_p of the Jacobian of the reduced equations at X mod p.  It is n
    exactly when X mod p is a simple zero (mu_p = 1), so it checks a bound of 1 without
    msolve."""
    n, p = len(s.point), s.prime
    rows = []
    for f in s.equations:
        row = [0] * n
        for e, c in f.items():
            for i in range(n):
                if e[i]:
                    v = c * e[i] * pow(s.point[i], e[i] - 1, p)
                    for j in range(n):
                        if j != i and e[j]:
                            v = v * pow(s.point[j], e[j], p)
                    row[i] = (row[i] + v) % p
        rows.append(row)
    return len(_pivot_columns(rows, n, p))


def _coefficient(f: Poly, i: int) -> Poly:
    """The coefficient of variable i in the linear polynomial f, as a field element."""
    terms = {(e[0],) + (0,) * (f.nvars - 1): c for e, c in f.terms.items()
             if e[i] == 1 and sum(e[1:]) == 1}
    return Poly(f.nvars, terms)


def _simple_root(minpoly: tuple[Fraction, ...], p: int) -> int | bool:
    """The smallest simple root of the minimal polynomial mod p, or ``False``."""
    import flint

    if any(c.denominator % p == 0 for c in minpoly) or minpoly[-1].numerator % p == 0:
        return False
    poly = flint.nmod_poly([_mod(c, p) for c in minpoly], p)
    simple = sorted(int(r) for r, mult in poly.roots() if mult == 1)
    return simple[0] if simple else False


def _value(x: Poly, p: int, root: int | None) -> int:
    """A field element (a polynomial in variable 0) mod p, with a -> root."""
    return sum(_scalar(c, e[0], p, root) for e, c in x.terms.items()) % p


def _scalar(c: Fraction, k: int, p: int, root: int | None) -> int:
    """``c * a^k`` mod p with a -> root (``a^0 = 1``, also over Q where root is None)."""
    return _mod(c, p) * pow(root or 0, k, p) % p


def _pivot_columns(rows: list[list[int]], m: int, p: int) -> list[int]:
    """The pivot columns of ``rows`` over F_p (their reduced row echelon form, by
    python-flint as in ``pipeline.rigidity.pebble``), in increasing order."""
    if not rows:
        return []
    import flint

    reduced, rank = flint.nmod_mat(rows, p).rref()
    return [next(j for j in range(m) if int(reduced[i, j])) for i in range(rank)]


def _mod(c: Fraction, p: int) -> int:
    """A rational number mod p (``ZeroDivisionError`` if p divides its denominator)."""
    if c.denominator % p == 0:
        raise ZeroDivisionError(p)
    return c.numerator * pow(c.denominator, -1, p) % p


@dataclass(frozen=True)
class Draw:
    """One prime and one linear form: ``D``, ``D'`` and the bound ``D - D'``."""

    prime: int
    quotient: int | None
    localised: int | None
    seconds: float

    @property
    def bound(self) -> int | None:
        if self.quotient is None or self.localised is None:
            return None
        return self.quotient - self.localised


def _draw(s: ReducedSystem, seed: int, deadline: float) -> Draw:
    """Both quotient dimensions for the prime of ``s`` and a linear form drawn with ``seed``."""
    n, p = len(s.point), s.prime
    names = [f"y{i}" for i in range(1, n + 1)]
    whole = msolve.quotient_over_prime(names, s.equations, p, _left(deadline))
    if whole.dimension is None:
        return Draw(p, None, None, whole.seconds)
    rng = random.Random(seed)
    c = [rng.randrange(1, p) for _ in range(n)]
    at_x = sum(ci * x for ci, x in zip(c, s.point)) % p
    # 1 - s * sum_i c_i (y_i - X_i), in the unknowns y_1..y_n, s
    rab: dict[tuple[int, ...], int] = {(0,) * (n + 1): 1}
    for i, ci in enumerate(c):
        e = [0] * (n + 1)
        e[i], e[n] = 1, 1
        rab[tuple(e)] = -ci % p
    if at_x:
        rab[(0,) * n + (1,)] = at_x
    extended = [{e + (0,): v for e, v in f.items()} for f in s.equations] + [rab]
    local = msolve.quotient_over_prime(names + ["s"], extended, p, _left(deadline))
    return Draw(p, whole.dimension, local.dimension, whole.seconds + local.seconds)


def _left(deadline: float) -> float:
    return max(0.1, deadline - time.perf_counter())


def modular_method(system: PolySystem, timeout: float) -> MethodResult:
    """Multiplicity of X by the modular count (module docstring): answered when the bound
    is 1, or when two draws give the same bound; otherwise ``not-decided`` with the bounds."""
    if not system.exact:
        return not_applicable(METHOD, APPROXIMATE)
    start = time.perf_counter()
    if any(not system.field.is_zero(v) for v in system.residuals()):
        return MethodResult(METHOD, status="not-a-zero",
                            message="X does not satisfy the equations exactly")
    deadline = start + timeout
    reduced = []
    for p in candidate_primes():
        r = reduce_modulo(system, p)
        if r is not None:
            reduced.append(r)
        if len(reduced) == DRAWS:
            break
    if len(reduced) < DRAWS:
        return not_applicable(METHOD, f"fewer than {DRAWS} of the {MAX_PRIMES} largest primes "
                              "below 2^31 are good for this system (a denominator, no simple "
                              "root of the minimal polynomial, or an equation vanishing mod p)",
                              time.perf_counter() - start)
    evidence = []
    if reduced[0].pinned:
        names = ", ".join(system.unknown_labels[j] for j in reduced[0].pinned)
        evidence.append(f"coordinate slice: {names} fixed at X instead of the slice of the "
                        f"trivial motions (transversal: the motions are independent there)")
    if not reduced[0].point:
        return not_applicable(METHOD, "no unknown is left after the coordinate slice",
                              time.perf_counter() - start, evidence, msolve.BACKEND)
    draws: list[Draw] = []
    try:
        for k, red in enumerate(reduced):
            p = red.prime
            draw = _draw(red, k, deadline)
            draws.append(draw)
            evidence.append(_draw_line(draw))
            if draw.quotient is None:
                return _result("not-decided", evidence, start, message=(
                    f"I modulo {p} is positive-dimensional: the modular count needs finitely "
                    "many zeros (X may still be isolated; local and global decide)"))
            if draw.bound is None or draw.bound < 1:
                return _result("cas-error", evidence, start, message=(
                    f"D = {draw.quotient} and D' = {draw.localised} modulo {p}, although X is "
                    "a zero (D - D' >= 1): msolve's bases are inconsistent"))
            if draw.bound == 1:
                rank = jacobian_rank_mod_p(red)
                if rank < len(red.point):
                    return _result("cas-error", evidence, start, message=(
                        f"D - D' = 1 modulo {p}, but the Jacobian at X mod p has rank {rank} < "
                        f"{len(red.point)}, so mu_p > 1: msolve's bases are inconsistent"))
                evidence.append(f"mu <= 1 and X is a zero: multiplicity 1, certified (consistent "
                                f"with the Jacobian at X mod p, of full rank {rank})")
                return _result("ok", evidence, start, multiplicity=1)
    except CasError as e:
        return failed(METHOD, e, time.perf_counter() - start, evidence)
    bounds = [d.bound for d in draws]
    if len(set(bounds)) == 1:
        evidence.append(f"both draws give mu <= {bounds[0]}; equal to mu unless both draws are "
                        "unlucky (a prime or a linear form each; docs/background.md, 'Modular "
                        "count'), so this value is not certified")
        return _result("ok", evidence, start, multiplicity=bounds[0])
    return _result("not-decided", evidence, start, message=(
        f"the draws give different bounds {bounds}: mu <= {min(bounds)}, and at least one "
        "draw was unlucky"))


def _draw_line(d: Draw) -> str:
    if d.bound is None:
        return f"p = {d.prime}: dim F_p[z]/I is infinite ({d.seconds:.2f} s)"
    return (f"p = {d.prime}: D = dim F_p[z]/I = {d.quotient}, D' = dim F_p[z,s]/(I, 1 - s*l) = "
            f"{d.localised} (random l through X), so mu <= D - D' = {d.bound} "
            f"({d.seconds:.2f} s)")


def _result(status: str, evidence: list[str], start: float, multiplicity: int | None = None,
            message: str = "") -> MethodResult:
    return MethodResult(METHOD, msolve.version(), status=status,  # type: ignore[arg-type]
                        multiplicity=multiplicity,
                        local_dimension=0 if multiplicity is not None else None,
                        seconds=time.perf_counter() - start, evidence=evidence,
                        message=message)
