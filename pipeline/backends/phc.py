"""phcpy back-end: homotopy continuation on square systems with floating-point coefficients.

phcpy runs in a subprocess (:mod:`pipeline.backends.phc_worker`) started through
:func:`~pipeline.backends.runner.run_script`, so a time-out kills its whole process group and
every failure becomes a :class:`~pipeline.backends.runner.CasError` (``not-installed`` when
phcpy cannot be imported, ``timeout``, ``crash``, ``cas-error``).

The input is a list of polynomials in the :data:`~pipeline.systems.floatsystem.FloatPoly` form (dict
exponent tuple -> complex).  They are printed into PHCpack syntax here, with the generated
names ``z1..zm`` and coefficients printed from the numbers with 17 significant digits, never
from user text:

>>> phc_polynomial({(2, 0): 1 + 0j, (0, 1): 2.5 - 0.5j}, 2)  # doctest: +NORMALIZE_WHITESPACE
'(1.00000000000000000E+00+0.00000000000000000E+00*i)*z1^2
 + (2.50000000000000000E+00-5.00000000000000000E-01*i)*z2;'

Methods:

``projective`` (default)
    the total-degree homotopy in a random affine chart of projective space: every polynomial
    is homogenised with an extra unknown ``z0`` (printed as ``z0``) and the chart equation
    ``a0 z0 + a1 z1 + ... + am zm = 1`` (random unit complex ``a_k`` from the seed) is
    added, so paths that go to infinity end at finite points with ``z0 ~ 0`` instead of
    diverging.  In plain affine tracking such paths stall at ``|z| ~ 1e5`` before t = 1 and
    (measured) can make another path jump onto a neighbouring solution.  The affine
    endpoint is ``z_k / z0``; ``homogeneous`` keeps ``(z0, z1, ..., zm)``.
``total-degree``
    the same homotopy in affine coordinates (start system ``z_k^{d_k} - 1``).
``blackbox``
    ``phc -b`` (``solver.solve``): polyhedral homotopies, fewer paths on sparse systems, but
    PHCpack drops the diverging paths, so ``paths`` is ``None`` and endpoints at infinity are
    not reported.

``track`` (:func:`track`)
    no start system of its own: given points are tracked through a chain of parameter
    homotopies between systems that differ in their constants (the local fibre count of
    :mod:`pipeline.methods.local_fibre`), in affine coordinates.

Every path of the first two has its endpoint returned (finite, at infinity, failed) with one
fixed ``gamma`` derived from the seed.

PHCpack's random generator is seeded with ``py2c_set_seed(seed)`` and the seed is reported.
The ``m :`` field of the endpoints is kept as ``phc_multiplicity`` only for the record: it is
unreliable (docs/backends.md, "PHCpack through phcpy"); cluster the endpoints yourself.
"""

from __future__ import annotations

import cmath
import json
import math
import random
import sys
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from pipeline.backends.runner import CasCrash, CasNotFound, CasOutput, CasScriptError, run_script

NAME = "phcpy"
FloatPoly = dict[tuple[int, ...], complex]

#: an endpoint with a coordinate larger than this (relative to max(1, |X|)) is "at infinity"
INFINITY = 1e8
#: a path whose end value of t differs from 1 by more than this did not reach the target
T_TOLERANCE = 1e-8


@dataclass(frozen=True)
class Endpoint:
    """The end of one solution path: coordinates and PHCpack's diagnostics.

    ``z``: affine coordinates (``inf`` where ``z0 = 0`` in the projective method);
    ``homogeneous``: ``(z0, z1..zm)`` for the projective method, else ``None``.
    ``err``: size of the last Newton correction; ``rco``: estimate of the inverse condition
    number of the Jacobian; ``res``: residual (of the system that was tracked).  ``t`` is
    the end value of the continuation parameter; only its real part means something (with
    ``tasks > 0`` PHCpack 2.4.86 reports a random imaginary part); ``reaches_t`` is false
    for the blackbox solver, which reports t = 0 for systems it solves without paths.
    ``phc_multiplicity`` is PHCpack's ``m :`` field (unreliable).
    """

    z: np.ndarray
    t: complex
    err: float
    rco: float
    res: float
    phc_multiplicity: int
    homogeneous: np.ndarray | None = None
    reaches_t: bool = True

    def kind(self, scale: float = 1.0) -> str:
        """``"finite"``, ``"infinity"`` (affine coordinates above ``INFINITY * max(1,
        scale)``, i.e. ``|z0|`` that small relative to the other homogeneous coordinates: the
        path went to infinity) or ``"failed"`` (NaN, or the path stopped before t = 1)."""
        big = INFINITY * max(1.0, scale)
        stopped = self.reaches_t and abs(self.t.real - 1) > T_TOLERANCE
        if self.homogeneous is not None:
            h = self.homogeneous
            if not np.all(np.isfinite(h)) or stopped:
                return "failed"
            rest = np.max(np.abs(h[1:]), initial=0.0)
            return "infinity" if abs(h[0]) * big < rest else "finite"
        if not np.all(np.isfinite(self.z)):
            return "failed"
        if np.max(np.abs(self.z), initial=0.0) > big:
            return "infinity"
        return "failed" if stopped else "finite"


@dataclass(frozen=True)
class PhcResult:
    """All endpoints of one run, the number of paths (``None`` for ``blackbox``), the time
    spent solving inside the worker, the time of the whole subprocess, the version string,
    seed and gamma."""

    endpoints: tuple[Endpoint, ...]
    paths: int | None
    seconds: float
    wall_seconds: float
    version: str
    seed: int
    gamma: complex
    method: str
    root_counts: str = ""

    def kinds(self, scale: float = 1.0) -> dict[str, int]:
        """How many endpoints are finite, at infinity, failed."""
        out = {"finite": 0, "infinity": 0, "failed": 0}
        for e in self.endpoints:
            out[e.kind(scale)] += 1
        return out

    def finite(self, scale: float = 1.0) -> list[Endpoint]:
        return [e for e in self.endpoints if e.kind(scale) == "finite"]


def _number(x: float) -> str:
    return f"{x:.17E}"


#: significant digits of a coefficient printed for a double-double or quad-double run
PRECISE_DIGITS = 66


def _precise_number(x: Any) -> str:
    """An mpmath number in exponent notation with :data:`PRECISE_DIGITS` digits."""
    text = x.context.nstr(x, PRECISE_DIGITS, min_fixed=1, max_fixed=0, strip_zeros=False)
    return text.upper()


def phc_coefficient(c: Any) -> str:
    """``(re+im*i)``: a Python number with both parts in ``%.17E`` (round-trips a double); an
    ``mpmath`` number (for the double-double and quad-double runs of :func:`track_levels`)
    with :data:`PRECISE_DIGITS` significant digits.

    >>> import mpmath
    >>> phc_coefficient(mpmath.mpc(0.25, -2))  # doctest: +ELLIPSIS
    '(2.500000000...000E-1-2.000000000...000*i)'
    >>> len(phc_coefficient(mpmath.mpc(0.25, -2)))   # 66 digits each: 70 + 68 + "(", "*i)"
    142
    """
    if hasattr(c, "context"):
        if not (c.context.isfinite(c.real) and c.context.isfinite(c.imag)):
            raise ValueError(f"coefficient {c} is not finite")
        re_text, im_text = _precise_number(c.real), _precise_number(c.imag)
    else:
        c = complex(c)
        if not (math.isfinite(c.real) and math.isfinite(c.imag)):
            raise ValueError(f"coefficient {c} is not finite")
        re_text, im_text = _number(c.real), _number(c.imag)
    sign = "" if im_text.startswith("-") else "+"
    return f"({re_text}{sign}{im_text}*i)"


def phc_polynomial(poly: FloatPoly, m: int, first: int = 1) -> str:
    """PHCpack text of ``poly`` in ``z<first>..``, ending with ``;`` (module doctest)."""
    terms = []
    for e, c in sorted(poly.items(), key=lambda kv: (-sum(kv[0]), tuple(-x for x in kv[0]))):
        if len(e) != m or any((not isinstance(k, (int, np.integer))) or k < 0 for k in e):
            raise ValueError(f"bad exponent {e} for {m} unknowns")
        if c == 0:
            continue
        mono = "*".join(f"z{k + first}" + (f"^{int(d)}" if d > 1 else "")
                        for k, d in enumerate(e) if d > 0)
        terms.append(phc_coefficient(c) + ("*" + mono if mono else ""))
    if not terms:
        raise ValueError("the zero polynomial cannot be passed to PHCpack")
    return " + ".join(terms) + ";"


def default_gamma(seed: int) -> complex:
    """A unit complex number determined by ``seed`` (the gamma trick), away from +-1 and +-i."""
    angle = random.Random(seed).uniform(0.1, 1.4) + (math.pi / 2) * (seed % 4)
    return cmath.exp(1j * angle)


def homogenize(poly: FloatPoly) -> FloatPoly:
    """``poly`` homogenised with a new first unknown ``z0``.

    >>> homogenize({(2, 0): 1 + 0j, (0, 1): 2 + 0j, (0, 0): -1 + 0j})
    {(0, 2, 0): (1+0j), (1, 0, 1): (2+0j), (2, 0, 0): (-1+0j)}
    """
    d = max((sum(e) for e, c in poly.items() if c != 0), default=0)
    return {(d - sum(e),) + tuple(e): c for e, c in poly.items() if c != 0}


def chart(m: int, seed: int) -> FloatPoly:
    """``a0 z0 + ... + am zm - 1`` with random unit complex ``a_k`` determined by ``seed``."""
    rng = random.Random(10_000 + seed)
    out: FloatPoly = {}
    for k in range(m + 1):
        e = [0] * (m + 1)
        e[k] = 1
        out[tuple(e)] = cmath.exp(2j * math.pi * rng.random())
    out[(0,) * (m + 1)] = -1 + 0j
    return out


def _check_square(polys: Sequence[FloatPoly], m: int) -> None:
    """Raise ``ValueError`` unless ``polys`` is square in ``m`` unknowns, each occurring."""
    if len(polys) != m:
        raise ValueError(f"PHCpack needs a square system: {len(polys)} equations, {m} unknowns")
    used = {k for p in polys for e, c in p.items() if c != 0 for k, d in enumerate(e) if d > 0}
    missing = [f"z{k + 1}" for k in range(m) if k not in used]
    if missing:
        raise ValueError(f"unknowns {', '.join(missing)} occur in no equation "
                         "(the solution set is not 0-dimensional)")


def _run_worker(job: dict, timeout: float) -> CasOutput:
    """Run :mod:`pipeline.backends.phc_worker` on ``job`` within ``timeout``; its output, or
    :class:`~pipeline.backends.runner.CasNotFound` when phcpy cannot be imported."""
    out = run_script(NAME, [sys.executable, "-m", "pipeline.backends.phc_worker"],
                     json.dumps(job), ".json", timeout)
    if "notinstalled" in out.tags:
        raise CasNotFound(NAME, "phcpy cannot be imported (install python3-phcpy, "
                          "scripts/setup.sh): " + out.one("notinstalled"), out.stdout)
    return out


def solve(polys: Sequence[FloatPoly], m: int, *, timeout: float = 60.0, seed: int = 1,
          gamma: complex | None = None, method: str = "projective", tasks: int = 0,
          _module: str = "phcpy") -> PhcResult:
    """Solve the square system ``polys = 0`` in ``m`` unknowns with phcpy in a subprocess.

    Raises ``ValueError`` on a non-square system, an unknown that occurs in no polynomial, or
    a zero polynomial, and :class:`~pipeline.backends.runner.CasError` subclasses on failures
    of the run (``timeout`` kills the worker's process group).
    """
    _check_square(polys, m)
    if method not in ("projective", "total-degree", "blackbox"):
        raise ValueError(f"unknown method {method!r}")
    gamma = default_gamma(seed) if gamma is None else complex(gamma)
    projective = method == "projective"
    if projective:
        names = [f"z{k}" for k in range(m + 1)]
        texts = [phc_polynomial(homogenize(p), m + 1, first=0) for p in polys]
        texts.append(phc_polynomial(chart(m, seed), m + 1, first=0))
    else:
        names = [f"z{k + 1}" for k in range(m)]
        texts = [phc_polynomial(p, m) for p in polys]
    job = {"names": names, "polys": texts,
           "method": "blackbox" if method == "blackbox" else "total-degree",
           "seed": int(seed), "gamma": [gamma.real, gamma.imag], "tasks": int(tasks),
           "module": _module}
    out = _run_worker(job, timeout)
    try:
        data = json.loads(out.one("result"))
    except (KeyError, json.JSONDecodeError) as exc:
        raise CasCrash(NAME, f"no readable result ({exc})", out.stdout) from None
    try:
        endpoints = tuple(_endpoint(e, projective, method != "blackbox")
                          for e in data["endpoints"])
    except (KeyError, TypeError) as exc:
        raise CasScriptError(NAME, f"malformed result ({exc})", out.stdout) from None
    return PhcResult(endpoints, data["paths"], data["seconds"], out.seconds,
                     out.one("version"), int(seed), gamma, method, data.get("root_counts", ""))


def _chain_job(systems: Sequence[Sequence[Any]], m: int, start: Sequence[np.ndarray],
               gammas: Sequence[complex], seed: int, tasks: int, module: str) -> dict:
    """The worker's job for a chain of parameter homotopies (:func:`track`,
    :func:`track_levels`), after checking the chain: at least two square systems in ``m``
    unknowns and one gamma per segment."""
    if len(systems) < 2 or len(gammas) != len(systems) - 1:
        raise ValueError("a chain of homotopies needs at least two systems and one gamma per "
                         "segment")
    for polys in systems:
        _check_square(polys, m)
    return {"names": [f"z{k + 1}" for k in range(m)], "method": "track", "seed": int(seed),
            "tasks": int(tasks),
            "systems": [[phc_polynomial(p, m) for p in polys] for polys in systems],
            "gammas": [[complex(g).real, complex(g).imag] for g in gammas],
            "start": [[[complex(c).real, complex(c).imag] for c in z] for z in start],
            "module": module}


def track(systems: Sequence[Sequence[FloatPoly]], m: int, start: Sequence[np.ndarray],
          gammas: Sequence[complex], *, timeout: float = 60.0, seed: int = 1,
          tasks: int = 0, _module: str = "phcpy") -> PhcResult:
    """Track the points ``start`` (solutions of ``systems[0]``) through the chain of
    parameter homotopies ``systems[0] -> systems[1] -> ... -> systems[-1]``, segment k being
    PHCpack's ``gamma_k (1 - t)^2 G + t^2 F`` (``G = systems[k]``, ``F = systems[k + 1]``),
    in affine coordinates, in a subprocess like :func:`solve`.

    The endpoints are those on the last system, one per start point, in order; a path that
    stopped before ``t = 1`` on any segment is ``failed`` (its point was tracked on from
    where it stopped).  ``paths`` counts the tracked segments of all points.  Every system
    must be square in ``m`` unknowns, each of which occurs in it.
    """
    job = _chain_job(systems, m, start, gammas, seed, tasks, _module)
    out = _run_worker(job, timeout)
    try:
        data = json.loads(out.one("result"))
        stops = [bool(k) for k in data["stopped"]]
        ends = [_endpoint(e, False, True) for e in data["endpoints"]]
    except (KeyError, TypeError, ValueError) as exc:
        raise CasCrash(NAME, f"no readable result ({exc})", out.stdout) from None
    if len(ends) != len(start) or len(stops) != len(start):
        raise CasScriptError(NAME, f"{len(ends)} endpoints for {len(start)} start points",
                             out.stdout)
    # a path that stopped on an earlier segment is failed even if a later one reached t = 1
    ends = [Endpoint(e.z, complex(0.0), e.err, e.rco, e.res, e.phc_multiplicity)
            if stopped else e for e, stopped in zip(ends, stops)]
    return PhcResult(tuple(ends), data["paths"], data["seconds"], out.seconds,
                     out.one("version"), int(seed), complex(gammas[0]), "track", "")


@dataclass(frozen=True)
class PreciseEndpoint:
    """The end of one path of :func:`track_levels` on one system of the chain: ``digits``,
    the coordinates as the decimal strings PHCpack printed (``(re, im)`` per unknown, about
    32 digits in double double, 64 in quad double); ``failed`` if the path stopped before
    t = 1 on this or an earlier segment, or a coordinate is not a number."""

    digits: tuple[tuple[str, str], ...]
    failed: bool
    err: float
    rco: float


@dataclass(frozen=True)
class LevelTrack:
    """Result of :func:`track_levels`: the endpoints on each target system (``levels[k]`` on
    ``systems[k + 1]``, one per start point, in order), the version string, the time spent
    tracking inside the worker and the time of the whole subprocess."""

    levels: tuple[tuple[PreciseEndpoint, ...], ...]
    version: str
    seconds: float
    wall_seconds: float


def track_levels(systems: Sequence[Sequence[Any]], m: int, start: Sequence[np.ndarray],
                 gammas: Sequence[complex], *, precision: str = "qd", newton: int = 2,
                 timeout: float = 60.0, seed: int = 1, tasks: int = 2,
                 _module: str = "phcpy") -> LevelTrack:
    """Track the points ``start`` (double precision solutions of ``systems[0]``) through the
    chain of parameter homotopies ``systems[0] -> systems[1] -> ...`` as :func:`track` does,
    in ``precision`` (``"dd"`` or ``"qd"``), with ``newton`` Newton steps on each target
    system, and return the endpoints on *every* target system with all their digits.  The
    polynomials may have ``mpmath`` coefficients (printed with :data:`PRECISE_DIGITS` digits).
    ``tasks`` is at least 1 (docs/backends.md, "PHCpack through phcpy": with no multitasking,
    PHCpack's double-double and quad-double trackers leave every path at t = 0).
    """
    if precision not in ("dd", "qd"):
        raise ValueError(f"unknown precision {precision!r} (dd or qd)")
    job = _chain_job(systems, m, start, gammas, seed, max(1, int(tasks)), _module)
    job.update(precision=precision, newton=int(newton), levels=True)
    out = _run_worker(job, timeout)
    try:
        data = json.loads(out.one("result"))
        levels = tuple(tuple(PreciseEndpoint(tuple((str(a), str(b)) for a, b in e["digits"]),
                                             bool(stopped) or not all(
                                                 math.isfinite(x) for c in e["z"] for x in c),
                                             float(e["err"]), float(e["rco"]))
                             for e, stopped in zip(level["endpoints"], level["stopped"]))
                       for level in data["levels"])
    except (KeyError, TypeError, ValueError) as exc:
        raise CasCrash(NAME, f"no readable result ({exc})", out.stdout) from None
    if len(levels) != len(systems) - 1 or any(len(level) != len(start) for level in levels):
        raise CasScriptError(NAME, f"{[len(level) for level in levels]} endpoints on the "
                             f"{len(systems) - 1} target systems for {len(start)} start points",
                             out.stdout)
    return LevelTrack(levels, out.one("version"), data["seconds"], out.seconds)


def _endpoint(e: dict, projective: bool, reaches_t: bool) -> Endpoint:
    v = np.array([complex(*c) for c in e["z"]])
    h = None
    if projective:
        h = v
        with np.errstate(divide="ignore", invalid="ignore"):
            v = h[1:] / h[0] if h[0] != 0 else np.full(len(h) - 1, complex(math.inf, 0))
    return Endpoint(v, complex(*e["t"]), e["err"], e["rco"], e["res"], e["m"], h, reaches_t)
