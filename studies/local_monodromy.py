"""Study (issue 12, item 1): can a numerical count find only the solutions near X, at a cost
that grows with the multiplicity instead of the Bezout number?  Not a method of the tool: what
became one is :mod:`pipeline.methods.local_fibre` (the ``numeric`` method's route for systems
with more than 512 paths per solve), which answers only where it can prove the count (a simple
zero: the tracked point moves exactly linearly towards X) and otherwise gives a lower bound.
The method does not use this study's stopping rule as a proof, and it refines every point by
Newton's method and compares points at the scale of their errors instead of this study's
fixed 1e-8; the cause of the overcount below (chain 8) was not traced.

Idea.  For a square system F with an isolated zero X of multiplicity mu, the map F is, near
X, a finite branched covering of degree mu of a neighbourhood of 0 (the local degree of a
finite map germ of a complete intersection is the dimension of its local algebra), and its
monodromy group over the complement of the branch locus is transitive (the preimage of a
small punctured ball near X is connected).  So: take z0 near X, p0 = F(z0); track the one
point z0 from F(z) = p0 to F(z) = p* (|p*| = delta); then, in loops p* -> p' -> p* through
random small p' with two random gamma constants, track every known point of the fibre over
p* and add the new ones; stop when `--stable` loops in a row add nothing.  The number of
points is the count; each path stays in the small ball of p-space, so far solutions are not
tracked at all.  The study runs it on the whole system (no Henneberg peel) of families whose
multiplicity is known, and prints the count, the paths tracked and the time.

Run by hand (needs phcpy, Debian's python3-phcpy made visible to the venv)::

    .venv/bin/python studies/local_monodromy.py [--delta 1e-8] [--stable 3]

What it does not do yet (and a method would have to): decide isolation (the count says
nothing about a positive-dimensional component), check the shrink of the fibre with delta,
use quad-double precision where the fibre of a deep point spreads like delta^(1/mu).

Measured on 2026-12-18 (2 cores, delta = 1e-8, stop after 3 loops without a new point; the
whole systems, unpinned, no peel)::

    case      unknowns  known mu  fibre count  paths  seconds  spread |z - X|
    nested 2  8         4         4            33     0.12     5.8e-05
    nested 3  10        8         4            31     0.18     6.9e-05
    nested 4  12        16        16           199    0.97     7.6e-05
    chain 6   12        16        8            63     0.39     0.00017
    chain 8   16        64        71           1427   32.49    0.00044
    laman 8   16        -         1            7      0.20     1.2e-09
    laman 12  24        -         1            7      0.42     3.5e-09
    laman 24  48        -         1            7      1.66     1.1e-09
    laman 60  120       -         1            7      19.24    4.3e-08

So the cost does follow the multiplicity (7 paths for a simple point even in 120 unknowns,
where the total-degree homotopy would track 2^117 paths), but this naive version miscounts:
three loops without a new point are no proof that the fibre is complete (nested 3, chain 6
stop at half), and chain 8 gives 71 > 64, so some endpoints are not points of the fibre or
duplicates were not merged.  A method needs an endpoint check and Newton refinement of every
fibre point, a duplicate test scaled to the fibre's spread, a stopping rule that can say
"not decided", and the shrink check between two deltas, before any count is reported.
"""

from __future__ import annotations

import argparse
import cmath
import contextlib
import io
import math
import os
import random
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.api import from_dict, polynomial_system  # noqa: E402
from pipeline.frameworks.families import collinear_chain, nested_flat_triangles, random_henneberg  # noqa: E402
from pipeline.texts.text import table  # noqa: E402
from pipeline.systems.floatsystem import evaluate, float_system  # noqa: E402


def _quiet_phcpy():
    """Import phcpy with its banner (printed on file descriptor 1) sent to /dev/null."""
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                from phcpy import solutions, trackers
        finally:
            os.dup2(saved, 1)
            os.close(saved)
    return solutions, trackers


def _track(trackers, dim: int, target: list[str], start: list[str], sols: list[str],
           gamma: complex) -> list[str]:
    """phcpy's ``standard_double_track`` with the number of variables given: phcpy counts the
    imaginary unit ``i`` of a complex constant as a symbol otherwise."""
    from phcpy import phcpy2c3 as c
    from phcpy.interface import (
        load_standard_solutions,
        store_standard_solutions,
        store_standard_system,
    )

    store_standard_system(target, nbvar=dim)
    c.py2c_copy_standard_container_to_target_system()
    store_standard_system(start, nbvar=dim)
    c.py2c_copy_standard_container_to_start_system()
    c.py2c_create_standard_homotopy_with_gamma(gamma.real, gamma.imag, 2)
    store_standard_solutions(dim, sols)
    c.py2c_copy_standard_container_to_start_solutions()
    c.py2c_solve_by_standard_homotopy_continuation(0)
    c.py2c_solcon_clear_standard_solutions()
    c.py2c_copy_standard_target_solutions_to_container()
    c.py2c_clear_standard_homotopy()
    c.py2c_clear_standard_operations_data()
    return load_standard_solutions()


def shifted(texts: list[str], p: list[complex]) -> list[str]:
    """``f_j - p_j = 0`` as phcpy strings."""
    return [f"{t} - ({c.real:.17e} + {c.imag:.17e}*i);" for t, c in zip(texts, p)]


def fibre_count(system, delta: float, stable: int, seed: int, solutions, trackers,
                limit: float) -> tuple[int | None, int, float, float]:
    """(count, paths, seconds, spread = largest |z - X| of the fibre over p*)."""
    rnd = random.Random(seed)
    names = system.unknown_names()
    texts = system.equation_texts()
    fs = float_system(system)
    x = list(fs.point)
    m = len(names)

    def unit(k: int) -> list[complex]:
        v = [complex(rnd.gauss(0, 1), rnd.gauss(0, 1)) for _ in range(k)]
        n = math.sqrt(sum(abs(c) ** 2 for c in v))
        return [c / n for c in v]

    def gamma() -> complex:  # angle away from pi: the path in p-space stays bounded
        return cmath.exp(1j * rnd.choice([1, -1]) * rnd.uniform(math.pi / 4, 3 * math.pi / 4))

    from phcpy.interface import store_standard_system
    from phcpy.phcpy2c3 import py2c_syscon_string_of_symbols

    store_standard_system(shifted(texts, [0j] * m), nbvar=m)
    order = [names.index(sym) for sym in py2c_syscon_string_of_symbols().split()]
    symbols = [names[k] for k in order]  # PHCpack's order: that of first appearance

    def track(points, p_from, p_to):
        start = [solutions.make_solution(symbols, [z[k] for k in order]) for z in points]
        with contextlib.redirect_stdout(io.StringIO()):
            ends = _track(trackers, m, shifted(texts, p_to), shifted(texts, p_from), start,
                          gamma())
        values = [solutions.strsol2dict(s) for s in ends]
        return [[complex(v[n]) for n in names] for v in values]

    start_time = time.perf_counter()
    z0 = [xi + 1e-3 * di for xi, di in zip(x, unit(m))]
    p0 = [evaluate(p, np.array(z0)) for p in fs.polys]
    p_star = [delta * c for c in unit(m)]
    fibre = track([z0], p0, p_star)
    paths = 1
    quiet = 0
    tol = 1e-8
    while quiet < stable:
        if time.perf_counter() - start_time > limit:
            return None, paths, time.perf_counter() - start_time, math.nan
        p_mid = [delta * c for c in unit(m)]
        there = track(fibre, p_star, p_mid)
        back = track(there, p_mid, p_star)
        paths += 2 * len(fibre)
        new = [z for z in back if all(max(abs(a - b) for a, b in zip(z, w)) > tol for w in fibre)]
        added = []
        for z in new:
            if all(max(abs(a - b) for a, b in zip(z, w)) > tol for w in added):
                added.append(z)
        fibre += added
        quiet = 0 if added else quiet + 1
    spread = max(math.sqrt(sum(abs(a - b) ** 2 for a, b in zip(z, x))) for z in fibre)
    return len(fibre), paths, time.perf_counter() - start_time, spread


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--delta", type=float, default=1e-8)
    ap.add_argument("--stable", type=int, default=3)
    ap.add_argument("--limit", type=float, default=120.0)
    args = ap.parse_args()
    solutions, trackers = _quiet_phcpy()
    cases = [("nested 2", nested_flat_triangles(2), 4), ("nested 3", nested_flat_triangles(3), 8),
             ("nested 4", nested_flat_triangles(4), 16), ("chain 6", collinear_chain(6), 16),
             ("chain 8", collinear_chain(8), 64)]
    cases += [(f"laman {n}", random_henneberg(n, 2, n, size=50, edge_split=0.5), None)
              for n in (8, 12, 24, 60)]
    rows = []
    for label, data, mu in cases:
        system = polynomial_system(from_dict(data, label))
        count, paths, secs, spread = fibre_count(system, args.delta, args.stable, 1, solutions,
                                                 trackers, args.limit)
        rows.append([label, str(system.m), "-" if mu is None else str(mu), str(count),
                     str(paths), f"{secs:.2f}", f"{spread:.2g}"])
        print(f"  {label} done", file=sys.stderr, flush=True)
    print(table(rows, ["case", "unknowns", "known mu", "fibre count", "paths", "seconds",
                       "spread |z - X|"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
