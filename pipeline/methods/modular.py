"""The modular count: an upper bound on the multiplicity of X from two Groebner bases over a
prime field, exact for all but finitely many primes (``docs/background.md``, "Modular
count").

For a prime p and a linear form l = sum_i c_i (z_i - X_i) with random c_i in F_p, let
``D = dim F_p[z]/I`` and ``D' = dim F_p[z, s]/(I + (1 - s*l))`` (Rabinowitsch: the second
quotient is ``F_p[z]/I`` localised at l, whose dimension is the sum of the multiplicities of
the zeros off the hyperplane l = 0).  Then

    mu(X) <= mu_p(X mod p) <= D - D',

the first inequality because the multiplicity can only grow under reduction modulo p (the
local algebra at X over Z_(p) is finite over the p-adic integers; its generic rank is at
least mu(X) and at most the dimension of its special fibre), the second because D - D' is the
sum of the multiplicities of the zeros mod p on the hyperplane, X among them.  Both are
equalities unless p is one of finitely many unlucky primes or l vanishes at another zero.
So a bound of 1 is the multiplicity (X is a zero); a larger bound is given as the
multiplicity only when a second draw (another prime, another l) gives the same bound, and
the evidence says that equality then rests on neither draw being unlucky.

Groebner bases by msolve's F4 (:mod:`pipeline.backends.msolve`).  Framework systems carry a
dense slice of the trivial motions; it is replaced by a coordinate slice (z_j = X_j for
coordinates j on which the trivial motions are independent), which is also transversal to the
orbit of X, so the local algebra is the same (``docs/background.md``, "Henneberg peel",
step (3) on slices), and the Groebner bases are much cheaper (``docs/backends.md``,
"msolve").  Over a number field the method does not apply (yet): it would need a prime where
the minimal polynomial has a root.
"""

from __future__ import annotations

import random
import time
from dataclasses import dataclass
from fractions import Fraction

from pipeline.algebra.poly import Poly
from pipeline.backends import msolve
from pipeline.backends.runner import CasError
from pipeline.methods.common import APPROXIMATE, failed, not_applicable
from pipeline.methods.results import MethodResult
from pipeline.systems.polysystem import PolySystem

METHOD = "modular"
#: the primes of the two draws, in order (the largest below 2^31, which msolve accepts);
#: one dividing a denominator of the system or of X is skipped
PRIMES = (2147483647, 2147483629, 2147483587, 2147483579, 2147483563, 2147483549)
DRAWS = 2


@dataclass(frozen=True)
class AffineSystem:
    """Equations over Q in unknowns ``y_1..y_n`` (exponent tuples of length n) and the point
    X, after the coordinate slice; ``pinned`` lists the original unknowns fixed at X."""

    equations: tuple[dict[tuple[int, ...], Fraction], ...]
    point: tuple[Fraction, ...]
    pinned: tuple[int, ...]


def coordinate_slice(system: PolySystem) -> AffineSystem:
    """The system with its slice of the trivial motions replaced by ``z_j = X_j`` for the
    first coordinates j on which the slice's motion vectors are independent (pivot columns
    of the slice's coefficient matrix), those unknowns substituted by their values.

    The slice equations are ``sum_i t_i (z_i - X_i) = 0`` for a basis t of the trivial
    motions at X (``pipeline.frameworks.system``); fixing coordinates J is transversal to
    the orbit exactly when the motions restricted to J are independent, which the pivot
    columns guarantee.
    """
    m, k = system.m, system.slice_equations
    point = [Fraction(x.constant_value()) for x in system.point]
    rows = [[Fraction(f.terms.get(_unit(system.nvars, i + 1), 0)) for i in range(m)]
            for f in system.equations[len(system.equations) - k:]] if k else []
    pinned = _pivot_columns(rows, m)
    values: list[Poly | None] = [None] * system.nvars
    for j in pinned:
        values[j + 1] = Poly.const(system.nvars, point[j])
    free = [i for i in range(m) if i not in pinned]
    equations = []
    for f in system.equations[: len(system.equations) - k]:
        g = f.substitute(values) if pinned else f
        equations.append({tuple(e[i + 1] for i in free): c for e, c in g.terms.items()})
    return AffineSystem(tuple(equations), tuple(point[i] for i in free), tuple(pinned))


def _unit(nvars: int, i: int) -> tuple[int, ...]:
    return tuple(1 if j == i else 0 for j in range(nvars))


def _pivot_columns(rows: list[list[Fraction]], m: int) -> list[int]:
    """The pivot columns of ``rows`` (Gaussian elimination over Q, columns in order)."""
    rows = [list(r) for r in rows]
    pivots: list[int] = []
    r = 0
    for col in range(m):
        pick = next((i for i in range(r, len(rows)) if rows[i][col] != 0), None)
        if pick is None:
            continue
        rows[r], rows[pick] = rows[pick], rows[r]
        for i in range(len(rows)):
            if i != r and rows[i][col] != 0:
                q = rows[i][col] / rows[r][col]
                rows[i] = [a - q * b for a, b in zip(rows[i], rows[r])]
        pivots.append(col)
        r += 1
        if r == len(rows):
            break
    return pivots


def _mod(c: Fraction, p: int) -> int:
    return c.numerator * pow(c.denominator, -1, p) % p


def _good_prime(s: AffineSystem, p: int) -> bool:
    """p divides no denominator, and no equation vanishes modulo p."""
    fractions = [c for f in s.equations for c in f.values()] + list(s.point)
    if any(c.denominator % p == 0 for c in fractions):
        return False
    return all(any(_mod(c, p) for c in f.values()) for f in s.equations)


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


def _draw(s: AffineSystem, p: int, seed: int, deadline: float) -> Draw:
    """Both quotient dimensions for the prime ``p`` and a linear form drawn with ``seed``."""
    n = len(s.point)
    names = [f"y{i}" for i in range(1, n + 1)]
    polys = [{e: _mod(c, p) for e, c in f.items() if _mod(c, p)} for f in s.equations]
    whole = msolve.quotient_over_prime(names, polys, p, _left(deadline))
    if whole.dimension is None:
        return Draw(p, None, None, whole.seconds)
    rng = random.Random(seed)
    c = [rng.randrange(1, p) for _ in range(n)]
    at_x = sum(ci * _mod(x, p) for ci, x in zip(c, s.point)) % p
    # 1 - s * sum_i c_i (y_i - X_i), in the unknowns y_1..y_n, s
    rab: dict[tuple[int, ...], int] = {(0,) * (n + 1): 1}
    for i, ci in enumerate(c):
        e = [0] * (n + 1)
        e[i], e[n] = 1, 1
        rab[tuple(e)] = -ci % p
    rab[(0,) * n + (1,)] = at_x
    extended = [{e + (0,): v for e, v in f.items()} for f in polys] + [rab]
    local = msolve.quotient_over_prime(names + ["s"], extended, p, _left(deadline))
    return Draw(p, whole.dimension, local.dimension, whole.seconds + local.seconds)


def _left(deadline: float) -> float:
    return max(0.1, deadline - time.perf_counter())


def modular_method(system: PolySystem, timeout: float) -> MethodResult:
    """Multiplicity of X by the modular count (module docstring): answered when the bound
    is 1, or when two draws give the same bound; otherwise ``not-decided`` with the bounds."""
    if not system.exact:
        return not_applicable(METHOD, APPROXIMATE)
    if not system.field.is_rational:
        return not_applicable(METHOD, "the system is over a number field; the modular count "
                              "works over Q (it would need a prime where the minimal "
                              "polynomial has a root); use local or global")
    start = time.perf_counter()
    deadline = start + timeout
    s = coordinate_slice(system)
    evidence = []
    if s.pinned:
        names = ", ".join(system.unknown_labels[j] for j in s.pinned)
        evidence.append(f"coordinate slice: {names} fixed at X instead of the slice of the "
                        f"trivial motions (transversal: the motions are independent there)")
    if not s.point:
        return not_applicable(METHOD, "no unknown is left after the coordinate slice",
                              time.perf_counter() - start, evidence, msolve.BACKEND)
    primes = [p for p in PRIMES if _good_prime(s, p)][:DRAWS]
    if len(primes) < DRAWS:
        return not_applicable(METHOD, f"fewer than {DRAWS} of the primes {PRIMES} are good "
                              "for this system", time.perf_counter() - start, evidence)
    draws: list[Draw] = []
    try:
        for k, p in enumerate(primes):
            draw = _draw(s, p, k, deadline)
            draws.append(draw)
            evidence.append(_draw_line(draw))
            if draw.bound is None:
                return _result("not-decided", evidence, start, message=(
                    f"I modulo {p} is positive-dimensional: the modular count needs finitely "
                    "many zeros (X may still be isolated; local and global decide)"))
            if draw.bound < 1:
                return _result("cas-error", evidence, start, message=(
                    f"D - D' = {draw.bound} < 1 modulo {p}, although X is a zero: "
                    "msolve's bases are inconsistent"))
            if draw.bound == 1:
                evidence.append("mu <= 1 and X is a zero: multiplicity 1 (certified by this "
                                "bound alone)")
                return _result("ok", evidence, start, multiplicity=1)
    except CasError as e:
        return failed(METHOD, e, time.perf_counter() - start, evidence)
    bounds = [d.bound for d in draws]
    if len(set(bounds)) == 1:
        evidence.append(f"both draws give mu <= {bounds[0]}; equal to mu unless both primes or "
                        "both linear forms are unlucky (docs/background.md, 'Modular count')")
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
