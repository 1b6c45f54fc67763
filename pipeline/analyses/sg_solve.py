"""The analysis ``sg solve``: the direct kinematics of a Stewart–Gough platform, its
realizations for the file's leg lengths counted exactly over C and over R
(``docs/background.md``, "Stewart–Gough platforms").

- prepare: the design's equations in Study parameters with the chart and ``s Δ = 1``
  (:func:`pipeline.platforms.system.design_equations`), over Q with integer coefficients;
- compute: msolve over Q (``-P 1``: the rational parametrization and the real roots, isolated
  exactly), and as a numerical cross-check the same system solved by homotopy continuation
  (phcpy, total degree, every path accounted for); the raw output is msolve's answer as text
  and phcpy's finite endpoints, with the design's numbers in floats for the residuals;
- judge: :func:`direct_kinematics` (pure): the exact counts and poses, and the numerical
  counts beside them (:func:`numerical_counts`; a contradiction is the outcome
  ``disagree``).

>>> from pipeline.analyses.models import load
>>> from pipeline.analyses.protocol import run
>>> octahedral = load("data/platforms/octahedral_generic_pose.toml")
>>> res = run(SG_SOLVE, octahedral, SolveOptions(cross_check=False))   # msolve only
>>> res.outcome, res.complex_count, res.real_count % 2   # 16 (published), mirrored pairs
('ok', 16, 0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from pipeline.analyses.protocol import Analysis, Options, option, plain
from pipeline.backends.msolve import parse_real_solutions
from pipeline.methods.modular import PRIMES
from pipeline.platforms.kinematics import SOLVE_SCHEMA, DirectKinematics, real_pose
from pipeline.texts.sg_text import direct_kinematics_text


@dataclass(frozen=True)
class SolveOptions(Options):
    """The options of ``flexion sg solve``: the numerical cross-check (on by default) and
    the time limit (default 120 s, for msolve and phcpy together)."""

    cross_check: bool = option(True, "do not cross-check the counts by homotopy continuation "
                               "(phcpy)", flag="--no-check")
    timeout: float = option(120.0, "wall-clock limit per file for msolve and phcpy together, "
                                   "in seconds (default 120)", metavar="S")


#: an endpoint is a solution when its scaled residual max_j |f_j(z)| / (sum_a |c_a| |z^a|)
#: is at most this (a refined double-precision root has about 1e-15)
RESIDUAL_TOL = 1e-8
#: two solutions are the same when |z - w| <= SAME * max(1, |z|)
SAME = 1e-6
#: a solution is real when |Im z| <= REAL * max(1, |z|)
REAL = 1e-8


def _integer_terms(poly: Any, generator: bool = False) -> dict[tuple[int, ...], int]:
    """The terms of a polynomial in the unknowns, times the common denominator: an integer
    polynomial with the same zeros.  Variable 0, the field generator ``a``, is left out over Q
    and with ``generator`` becomes the last unknown."""
    terms = {(e[1:] + e[:1]) if generator else e[1:]: c for e, c in poly.terms.items()}
    den = 1
    for c in terms.values():
        den = den * c.denominator // math.gcd(den, c.denominator)
    return {e: int(c * den) for e, c in terms.items()}


def prepare_solve(model: Any, options: SolveOptions) -> dict[str, Any]:
    """The design's equations as integer polynomials, and what the judge needs."""
    from pipeline.platforms.system import (
        DESIGN_CHART,
        DESIGN_UNKNOWNS,
        design_equations,
        hyperplane_equations,
    )

    field = model.field
    generator = not field.is_rational
    names = list(DESIGN_UNKNOWNS) + (["a"] if generator else [])
    # over Q(a): a is one more unknown, its minimal polynomial one more equation; msolve then
    # solves for every conjugate of a at once, and the judge keeps the design's own a
    minpoly = ([_integer_terms(field.minpoly_poly(1 + len(DESIGN_UNKNOWNS)), True)]
               if generator else [])
    terms = lambda fs: [_integer_terms(f, generator) for f in fs] + minpoly  # noqa: E731
    num = field.approx_value
    return {"file": model.file, "name": model.name, "names": names,
            "polys": terms(design_equations(model)),
            "hyperplane_polys": [terms(hyperplane_equations(model, k)) for k in range(3)],
            "float_polys": _float_design(model) if generator else None,
            "field": None if not generator else {
                "minpoly": [str(c) for c in field.minpoly], "approx": field.approx,
                "generator": field.generator},
            "chart": list(DESIGN_CHART),
            "base": [[num(x) for x in p] for p in model.base],
            "platform": [[num(x) for x in p] for p in model.platform],
            "legs2": [num(x) for x in model.legs2]}


def _float_design(model: Any) -> list[list[list]]:
    """The design's 9 equations with a's value put in (doubles): phcpy's system over C for
    the design's own a, as [[exponents, coefficient], ...] per equation."""
    from pipeline.platforms.system import design_equations

    out = []
    for f in design_equations(model):
        terms: dict[tuple[int, ...], float] = {}
        for e, c in f.terms.items():
            terms[e[1:]] = terms.get(e[1:], 0.0) + float(c) * model.field.approx ** e[0]
        out.append([[list(e), c] for e, c in terms.items() if c != 0])
    return out


def compute_solve(prepared: dict[str, Any], options: SolveOptions) -> dict[str, Any]:
    """msolve over Q on the prepared equations: its answer as text (or the error)."""
    from pipeline.backends import msolve
    from pipeline.backends.runner import CasError

    import time

    start = time.perf_counter()
    raw = {k: v for k, v in prepared.items()
           if k not in ("polys", "hyperplane_polys", "float_polys")}
    try:
        raw["msolve"], raw["seconds"] = msolve.solve_over_q(prepared["names"],
                                                            prepared["polys"], options.timeout)
        raw["version"] = msolve.version()
    except CasError as e:
        raw["error"] = {"kind": e.kind, "message": str(e)}
    answer = parse_real_solutions(raw["msolve"], raw["names"]) if "msolve" in raw else None
    if answer is not None and answer.dimension == 0:
        raw["hyperplane"] = _hyperplane(prepared, options.timeout
                                        - (time.perf_counter() - start))
    if options.cross_check:
        conjugates = len(prepared["field"]["minpoly"]) - 1 if prepared["field"] else 1
        raw["phc"] = _homotopy_endpoints(prepared, options.timeout - (time.perf_counter() - start),
                                         answer.degree // conjugates if answer and
                                         answer.degree is not None else None)
    if answer is not None and answer.dimension == 0:   # after phcpy: evidence beside it only
        raw["quotients"] = _quotients_mod_p(prepared, options.timeout
                                            - (time.perf_counter() - start))
    return plain(raw)


def _hyperplane(prepared: dict[str, Any], left: float) -> list[dict[str, Any]]:
    """msolve over Q on the three parts of the chart's hyperplane
    (:func:`pipeline.platforms.system.hyperplane_equations`): [{part, dimension}] (-1: no
    solution) or [{part, error}]."""
    import time

    from pipeline.backends import msolve
    from pipeline.backends.runner import CasError

    out, deadline = [], time.perf_counter() + left
    for k, polys in enumerate(prepared["hyperplane_polys"]):
        remaining = deadline - time.perf_counter()
        if remaining <= 1:
            out.append({"part": k, "error": "no time left"})
            continue
        try:
            text, _ = msolve.solve_over_q(prepared["names"], polys, remaining)
            out.append({"part": k, "dimension": parse_real_solutions(text, prepared["names"])
                        .dimension})
        except (CasError, ValueError) as e:
            out.append({"part": k, "error": str(e)})
    return out


#: the primes of the multiplicity check: the first two of the modular method
SIMPLE_PRIMES = PRIMES[:2]
#: the number of realizations of a general 6-6 platform over C (Raghavan 1993; Husty 1996)
GENERIC_COUNT = 40


def _quotients_mod_p(prepared: dict[str, Any], left: float) -> list[dict[str, Any]]:
    """``dim F_p[z]/I`` of the design's ideal (msolve's Gröbner basis over F_p, counting
    multiplicities) for the primes :data:`SIMPLE_PRIMES`: [{prime, dimension, seconds}] or
    [{prime, error}]."""
    import time

    from pipeline.backends import msolve
    from pipeline.backends.runner import CasError

    out = []
    deadline = time.perf_counter() + left
    for p in SIMPLE_PRIMES:
        remaining = deadline - time.perf_counter()
        if remaining <= 1:
            out.append({"prime": p, "error": "no time left"})
            continue
        try:
            run = msolve.quotient_over_prime(prepared["names"], prepared["polys"], p, remaining)
            out.append({"prime": p, "dimension": run.dimension, "seconds": run.seconds})
        except (CasError, ValueError) as e:
            out.append({"prime": p, "error": str(e)})
    return out


def _homotopy_endpoints(prepared: dict[str, Any], left: float,
                        expected: int | None) -> dict[str, Any]:
    """phcpy on the same 9 equations, with seed 1 and, if it found fewer than ``expected``
    distinct solutions (msolve's count) and time is left, seed 2 (another random gamma: paths
    that fail with one usually succeed with the other): each run's finite endpoints as
    [re, im] pairs and path counts, or the error."""
    import time

    from pipeline.backends import phc
    from pipeline.backends.runner import CasError

    # each equation divided by its largest coefficient: the integer forms of decimal data
    # have coefficients up to 1e13, with which the tracker failed on 383 of 384 paths
    # (Dietmaier's design)
    # over Q(a): the equations with the design's a put in (phcpy solves for that a only)
    source = ([{tuple(e): c for e, c in f} for f in prepared["float_polys"]]
              if prepared.get("float_polys") else prepared["polys"])
    polys = [{e: complex(c / max(abs(v) for v in f.values())) for e, c in f.items()}
             for f in source]
    deadline = time.perf_counter() + left
    out: dict[str, Any] = {"runs": [],
                           "polys": [[[list(e), c] for e, c in f.items()] for f in source]}
    for seed in (1, 2):
        remaining = deadline - time.perf_counter()
        if remaining <= 1:
            if not out["runs"]:
                out["error"] = {"kind": "timeout", "message": "no time left for phcpy"}
            break
        try:
            r = phc.solve(polys, len(polys), timeout=remaining, seed=seed)
        except (CasError, ValueError) as e:
            if not out["runs"]:
                out["error"] = {"kind": getattr(e, "kind", "bad-input"), "message": str(e)}
            break
        out["version"] = r.version
        out["runs"].append({"seed": seed, "seconds": r.seconds, "paths": r.paths,
                            "kinds": r.kinds(),
                            "finite": [[[float(z.real), float(z.imag)] for z in e.z]
                                       for e in r.finite()]})
        if expected is not None and numerical_counts(out)[0] >= expected:
            break
    return out


def _clusters(phc_raw: dict[str, Any]) -> list[tuple[list[tuple[Any, int]], int]]:
    """Per run of phcpy: its solutions (the finite endpoints whose scaled residual is at most
    :data:`RESIDUAL_TOL`, merged within :data:`SAME`), each with the number of its paths that
    ended there, and the number of paths that did not end on a solution."""
    import numpy as np

    from pipeline.systems.compiled import CompiledSystem

    polys = [{tuple(e): complex(c) for e, c in f} for f in phc_raw["polys"]]
    system = CompiledSystem(polys, len(polys))
    out = []
    for run in phc_raw["runs"]:
        found: list[tuple[np.ndarray, int]] = []
        for pair in run["finite"]:
            z = np.array([complex(a, b) for a, b in pair])
            scale = np.maximum(system.absolute(z), 1e-300)
            if float(np.max(np.abs(system.values(z)) / scale)) > RESIDUAL_TOL:
                continue
            for k, (w, c) in enumerate(found):
                if _same(z, w):
                    found[k] = (w, c + 1)
                    break
            else:
                found.append((z, 1))
        out.append((found, sum(run["kinds"].values()) - sum(c for _, c in found)))
    return out


def _same(z: Any, w: Any) -> bool:
    import numpy as np

    return bool(np.linalg.norm(z - w) <= SAME * max(1.0, np.linalg.norm(z)))


def numerical_counts(phc_raw: dict[str, Any]) -> tuple[int, int, int]:
    """The distinct solutions among the finite endpoints of every run (:func:`_clusters`,
    merged across the runs), the real ones among them (:data:`REAL`), and the fewest paths of
    one run that did not end on a solution."""
    import numpy as np

    runs = _clusters(phc_raw)
    distinct: list[Any] = []
    for found, _ in runs:
        for z, _ in found:
            if not any(_same(z, w) for w in distinct):
                distinct.append(z)
    real = sum(1 for z in distinct if np.linalg.norm(z.imag) <= REAL * max(1.0, np.linalg.norm(z)))
    return len(distinct), real, min((missed for _, missed in runs), default=0)


def direct_kinematics(raw: dict[str, Any]) -> DirectKinematics:
    """The judge of ``flexion sg solve``: msolve's answer in ``raw`` (keys ``file``, ``name``,
    ``base``, ``platform``, ``legs2`` as floats for the residuals, ``chart``, ``msolve`` the
    answer's text or None, ``error`` the back-end error kind and message, ``version``,
    ``seconds``) as a :class:`DirectKinematics`."""
    res = DirectKinematics(raw["file"], raw["name"], "ok", chart=tuple(raw["chart"]),
                           backend=raw.get("version", ""), seconds=raw.get("seconds", 0.0))
    res.evidence.append(f"system: the six leg quadrics and the Study quadric in e0..g3, the "
                        f"chart {' + '.join(f'{c}*e{i}' for i, c in enumerate(res.chart))} = 1 "
                        "and s*(e0^2 + e1^2 + e2^2 + e3^2) = 1 (9 equations in 9 unknowns)")
    if raw.get("error"):
        res.status, res.message = raw["error"]["kind"], raw["error"]["message"]
        res.evidence.append(res.message)
        return res
    answer = parse_real_solutions(raw["msolve"], raw["names"])
    if answer.dimension == -1:
        res.status, res.complex_count, res.real_count = "no-solution", 0, 0
        res.message = "no realization over C with these leg lengths"
    elif answer.dimension != 0:
        res.status = "positive-dimensional"
        res.message = ("infinitely many realizations over C: a self-motion, or a degenerate "
                       "design (msolve: the ideal is positive-dimensional)")
    else:
        boxes = answer.boxes
        if raw.get("field"):
            try:
                boxes = _own_conjugate(res, raw["field"], answer)
            except ValueError as e:      # the conjugates not separated: no count is claimed
                res.status, res.message = "incomplete", f"over Q(a): {e}"
                res.evidence.append(res.message)
                return res
        res.complex_count, res.real_count = answer.degree // _conjugates(raw), len(boxes)
        res.poses = [real_pose(b, raw["base"], raw["platform"], raw["legs2"]) for b in boxes]
        res.message = (f"{res.complex_count} realizations over C, {res.real_count} of them "
                       "real")
        if answer.ideal_degree is not None and answer.ideal_degree != answer.degree:
            res.message = (f"{res.complex_count} distinct realizations over C "
                           f"({answer.ideal_degree // _conjugates(raw)} with multiplicity), "
                           f"{res.real_count} of them real")
        res.evidence.append("msolve over Q: the rational parametrization has an eliminating "
                            f"polynomial of degree {answer.degree} (the distinct complex "
                            f"solutions); real root isolation gives {len(answer.boxes)} boxes")
    res.evidence.append(res.message)
    if "phc" in raw:
        _cross_check(res, raw["phc"])
    if res.complex_count:
        _multiplicities(res, raw, answer)
    if "hyperplane" in raw:
        _hyperplane_check(res, raw["hyperplane"])
    return res


def _hyperplane_check(res: DirectKinematics, parts: list[dict[str, Any]]) -> None:
    """Are the counts complete?  Yes when no part of the chart's hyperplane has a
    realization (msolve: no solution over C for each); a realization there is not counted,
    and the outcome is then ``undecided`` with the reason."""
    chart = " + ".join(f"{c}*e{i}" for i, c in enumerate(res.chart))
    if all(p.get("dimension") == -1 for p in parts):
        res.chart_complete = True
        res.evidence.append(f"complete: no realization lies on the chart's hyperplane {chart} = 0 "
                            "(msolve over Q: no solution over C with e0 = 1; e0 = 0, e1 = 1; "
                            "or e0 = e1 = 0, e2 = 1)")
    elif any("dimension" in p and p["dimension"] != -1 for p in parts):
        res.chart_complete = False
        res.status = "incomplete"
        res.message = (f"some realization lies on the chart's hyperplane {chart} = 0 and is not "
                       "counted: the counts are those off it")
        res.evidence.append(res.message)
    else:
        res.evidence.append("completeness not decided: msolve on the chart's hyperplane: "
                            + "; ".join(p["error"] for p in parts if "error" in p))


def _conjugates(raw: dict[str, Any]) -> int:
    """The degree of the field of the design's numbers (1 over Q): msolve, solving with a as
    an unknown, finds the realizations of every conjugate design, as many for each."""
    return len(raw["field"]["minpoly"]) - 1 if raw.get("field") else 1


def _own_conjugate(res: DirectKinematics, field: dict[str, Any], answer: Any) -> tuple:
    """The real boxes of the design's own a: those whose interval of a lies in the isolating
    interval of the real root of a's minimal polynomial nearest to its value (sympy's exact
    isolation).  The counts over C of the conjugate designs are equal (each is the image of
    the other under an automorphism of C), so the complex count is msolve's divided by the
    degree; each conjugate's count is checked to be an integer."""
    from fractions import Fraction

    from pipeline.algebra.real_roots import isolating_interval

    minpoly = tuple(Fraction(c) for c in field["minpoly"])
    lo, hi = isolating_interval(minpoly, field["approx"])
    d = len(minpoly) - 1
    if answer.degree % d or (answer.ideal_degree or 0) % d:
        raise ValueError(f"msolve found {answer.degree} solutions for {d} conjugate designs")
    own = []
    for box in answer.boxes:
        a_lo, a_hi = (Fraction(*box[-1][0]), Fraction(*box[-1][1]))
        if lo <= a_lo and a_hi <= hi:
            own.append(box)
        elif not (a_hi < lo or a_lo > hi):
            raise ValueError("a box of a overlaps the isolating interval of the design's a")
    res.evidence.append(f"over Q(a), a = {field['generator']} (minimal polynomial of degree "
                        f"{d}): msolve solved for a too, {answer.degree} solutions for the "
                        f"{d} conjugate designs; the design's own a lies in [{float(lo):.12g}, "
                        f"{float(hi):.12g}], which holds {len(own)} of the "
                        f"{len(answer.boxes)} real ones")
    return tuple(own)


def _multiplicities(res: DirectKinematics, raw: dict[str, Any], answer: Any) -> None:
    """Is every realization simple?  The tests, each stated in the evidence:

    - msolve over Q (exact): the parametrization's header counts the solutions with
      multiplicity, its eliminating polynomial the distinct ones; equal exactly when every
      solution is simple (``res.with_multiplicity``);
    - the count: for the family of all 6-6 designs the number of isolated solutions of a
      member, counted with multiplicity, is at most the generic number 40 (parameter
      continuation: Morgan and Sommese 1989; Sommese and Wampler 2005, Theorem 7.1.1), so 40
      distinct solutions are all simple (a proof, independent of msolve's header);
    - msolve over F_p: ``dim F_p[z]/I`` for two primes, a Gröbner basis instead of a
      parametrization: the count with multiplicity again (a prime that divides the wrong
      numbers can differ: stated, not decided on);
    - phcpy: in a total-degree homotopy with a random gamma, a solution of multiplicity m is
      the end of m paths; each solution reached by exactly one path of its run (merged within
      :data:`SAME`) is numerical evidence of multiplicity 1.

    The outcome is ``disagree`` when the count's proof and msolve over Q contradict each
    other."""
    d = _conjugates(raw)
    n = res.complex_count
    total = None if answer.ideal_degree is None else answer.ideal_degree // d
    res.with_multiplicity = total
    exact = None if total is None else total == n
    if exact is not None:
        res.evidence.append(f"multiplicities (msolve over Q): {total} solutions counted with "
                            f"multiplicity, {n} distinct: "
                            + ("every realization is simple" if exact else
                               f"some realization is multiple ({total - n} more with "
                               "multiplicity than distinct)"))
    if n == GENERIC_COUNT:
        res.evidence.append(f"multiplicities (count): {n} distinct realizations, and a design "
                            f"has at most {GENERIC_COUNT} counted with multiplicity (parameter "
                            "continuation, Sommese and Wampler 2005, Thm 7.1.1): every "
                            "realization is simple")
        if exact is False:
            res.simple_disagreement = True
            res.evidence.append("DISAGREE: the count proves every realization simple, msolve's "
                                "header counts more with multiplicity")
    dims = [q.get("dimension") for q in raw.get("quotients", []) if "error" not in q]
    res.modular_dimensions = dims
    if dims:
        same = all(dim == answer.ideal_degree for dim in dims)
        res.evidence.append(f"msolve over F_p (p = {', '.join(str(q['prime']) for q in raw['quotients'] if 'error' not in q)}): "
                            f"dim F_p[z]/I = {', '.join(map(str, dims))}"
                            + (", the count with multiplicity over Q" if same else
                               f", not the {answer.ideal_degree} over Q (an unlucky prime, or "
                               "a mistake: shown, not used)"))
    if raw.get("quotients") and len(dims) < len(raw["quotients"]):
        res.evidence.append("msolve over F_p did not answer for every prime: "
                            + "; ".join(q["error"] for q in raw["quotients"] if "error" in q))
    res.all_simple = True if n == GENERIC_COUNT else exact
    if "phc" in raw and "error" not in raw["phc"]:
        res.paths_per_solution = _paths_per_solution(raw["phc"])
        if res.paths_per_solution is not None:
            res.evidence.append(f"phcpy: each solution found is the end of at most "
                                f"{res.paths_per_solution} path(s) of its run"
                                + (" (numerical evidence of multiplicity 1)"
                                   if res.paths_per_solution == 1 else ""))


def _paths_per_solution(phc_raw: dict[str, Any]) -> int | None:
    """The largest number of paths of one run that ended on one solution (:func:`_clusters`);
    None without solutions."""
    counts = [c for found, _ in _clusters(phc_raw) for _, c in found]
    return max(counts) if counts else None


def _cross_check(res: DirectKinematics, phc_raw: dict[str, Any]) -> None:
    """The numerical counts beside the exact ones: equal (agree), fewer with failed paths
    (incomplete: agree stays None), or different (agree False: shown, the outcome
    ``disagree``)."""
    if "error" in phc_raw:
        res.evidence.append(f"phcpy cross-check did not run to the end: "
                            f"{phc_raw['error']['message']}")
        return
    count, real, failed = numerical_counts(phc_raw)
    res.numeric_count, res.numeric_real, res.numeric_failed = count, real, failed
    runs = phc_raw["runs"]
    line = (f"phcpy ({phc_raw['version']}, {len(runs)} run(s) of {runs[0]['paths']} paths, "
            f"seeds {', '.join(str(r['seed']) for r in runs)}, "
            f"{sum(r['seconds'] for r in runs):.2f} s): {count} distinct solutions, {real} real "
            f"(scaled residual <= {RESIDUAL_TOL:g}, merged within {SAME:g}, real when "
            f"|Im z| <= {REAL:g} |z|); at least {failed} paths of a run ended elsewhere (at "
            "infinity, on Delta = 0 or failed)")
    if res.complex_count is None:
        res.evidence.append(line)
        return
    if (count, real) == (res.complex_count, res.real_count):
        res.agree = True
        res.evidence.append(line + ": the same counts as msolve")
    elif count < res.complex_count and real <= (res.real_count or 0):
        res.evidence.append(line + f": fewer than msolve's {res.complex_count} (paths lost): "
                                   "the cross-check is incomplete")
    else:
        res.agree = False
        res.evidence.append(line + f": DISAGREES with msolve ({res.complex_count} complex, "
                                   f"{res.real_count} real)")


SG_SOLVE = Analysis(
    name="solve",
    help="the direct kinematics of a Stewart-Gough platform: its realizations for the file's "
         "leg lengths, counted exactly over C and over R, each real pose with its residuals",
    kinds=("platform",),
    options=SolveOptions, prepare=prepare_solve, compute=compute_solve,
    judge=direct_kinematics, text=direct_kinematics_text, schema=SOLVE_SCHEMA,
    file_help="Stewart-Gough platform file (TOML)", command="sg solve")
