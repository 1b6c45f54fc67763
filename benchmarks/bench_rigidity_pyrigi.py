"""Benchmark of infinitesimal rigidity against PyRigi, in the same run, on random Laman
frameworks (Henneberg type I: each new vertex on two bars to two older ones; random integer
coordinates), issue 13.

For each row, the same framework goes to

- PyRigi 1.3: ``rigidity_matrix_rank()`` and ``is_inf_rigid()`` (exact: sympy's
  ``Matrix.rank``), or with ``numerical=True`` (numpy, tolerance 1e-9), each in a child process
  with a time limit (``--limit``, default 120 s; a PyRigi call past it shows as ``> limit``);
- flexion: the exact rank of R(X) by python-flint (the sparse rows scaled to integers) and
  the whole ``infinitesimal_rigidity`` analysis (flexes, stresses, second order, pebble game);
  for the numerical rows the SVD of :mod:`pipeline.rigidity.numerical`.

The answers (rank, infinitesimally rigid) must be equal; the table says so per row.  PyRigi is
not a dependency of flexion: run with an environment that has both::

    python3 -m venv /tmp/pyrigi-venv && /tmp/pyrigi-venv/bin/pip install pyrigi==1.3.0 -e .
    /tmp/pyrigi-venv/bin/python benchmarks/bench_rigidity_pyrigi.py [--limit S] [--quick] [--n N]

Measured on this machine kind (2 cores, nothing else running; PyRigi 1.3.0, python-flint
0.9; seconds; 2026-12-18; "analysis" is the whole ``infinitesimal_rigidity``: flexes,
stresses, second order, pebble game; in the numerical rows "rank" is R(X) and its singular
values, "analysis" adds the flexes and stresses).  Rows of n <= 200 with ``--limit 100``, the
rows of n = 1000 with ``--limit 300 --n 1000`` (with the limit of 100 s PyRigi timed out there
and the speed-up read "> 75"):

       n   |x|<=      kind | PyRigi rank inf_rigid | ours rank analysis | speed-up answers
      30      10     exact |       0.511     0.488 |     0.030    0.036 |      17x equal
      30 1000000     exact |       5.104     5.088 |     0.005    0.024 |    1060x equal
     100      10     exact |       > 100     > 100 |     0.025    0.179 |  > 3987x
     100 1000000     exact |       > 100     > 100 |     0.030    0.181 |  > 3293x
     200      10     exact |       > 100     > 100 |     0.127    0.934 |   > 788x
     200 1000000     exact |       > 100     > 100 |     0.138    0.711 |   > 727x
     200      10 numerical |       5.281     5.233 |     0.045    0.099 |     116x equal
     200 1000000 numerical |       5.408     5.471 |     0.042    0.045 |     130x equal
    1000      30 numerical |     137.756   135.741 |     1.184    3.469 |     116x equal
    1000 1000000 numerical |     146.194   138.333 |     1.383    1.437 |     106x equal

    process start-up with the import: PyRigi 1.34 s, flexion 0.15 s

Every row where PyRigi takes over a second is at least 100x faster here (the 30-vertex row
with small coordinates, where PyRigi takes half a second, is 17x).  Our numerical time is
building R(X) (exact, then converted to doubles in one step) and numpy's singular values;
numpy is imported before the timing starts, as PyRigi's child starts its clock after its
imports.  The definitions are in ``docs/background.md``, "Infinitesimal and second-order
rigidity".
"""

from __future__ import annotations

import argparse
import json
import random
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

import numpy  # noqa: E402, F401 - imported before timing, as PyRigi's child times after its imports

from pipeline.algebra.linalg import sparse_rank  # noqa: E402
from pipeline.api import framework, infinitesimal_rigidity  # noqa: E402
from pipeline.rigidity.matrix import rigidity_matrix  # noqa: E402
from pipeline.rigidity.numerical import numerical_flexes_and_stresses, numerical_rank  # noqa: E402

_PYRIGI_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
from pyrigi import Framework, Graph
edges, pos, numerical = json.loads(sys.stdin.read())
F = Framework(Graph([tuple(e) for e in edges]), {int(k): v for k, v in pos.items()})
t1 = time.perf_counter()
rank = F.rigidity_matrix_rank(numerical=numerical)
t2 = time.perf_counter()
rigid = F.is_inf_rigid(numerical=numerical)
t3 = time.perf_counter()
print(json.dumps({"rank": int(rank), "rigid": bool(rigid), "import": t1 - t0, "rank_s": t2 - t1,
                  "rigid_s": t3 - t2}))
"""


def laman(n: int, size: int, seed: int) -> tuple[list[tuple[int, int]], dict[int, list[int]]]:
    if (2 * size + 1) ** 2 < 2 * n:
        raise ValueError(f"size: |x| <= {size} leaves too few distinct points for n = {n}")
    rnd = random.Random(seed)
    edges = [(0, 1)]
    for v in range(2, n):
        a, b = rnd.sample(range(v), 2)
        edges += [(a, v), (b, v)]
    pos, seen = {}, set()
    for v in range(n):  # distinct points (a bar of length zero is refused)
        while (p := (rnd.randint(-size, size), rnd.randint(-size, size))) in seen:
            pass
        seen.add(p)
        pos[v] = list(p)
    return edges, pos


def pyrigi(edges, pos, numerical: bool, limit: float) -> dict | None:
    try:
        out = subprocess.run([sys.executable, "-c", _PYRIGI_CHILD], capture_output=True,
                             text=True, timeout=limit,
                             input=json.dumps([edges, {str(k): v for k, v in pos.items()},
                                               numerical]))
    except subprocess.TimeoutExpired:
        return None
    if out.returncode != 0:
        raise RuntimeError(out.stderr[-500:])
    return json.loads(out.stdout)


def ours(edges, pos, numerical: bool) -> dict:
    fw = framework(edges, pos)  # reading the input, like PyRigi's Framework(...): not timed
    t0 = time.perf_counter()
    matrix = rigidity_matrix(fw)
    if numerical:
        nr = numerical_rank(matrix)
        t1 = time.perf_counter()
        nf = numerical_flexes_and_stresses(matrix, nr)
        t2 = time.perf_counter()
        full = 2 * len(pos) - 3
        return {"rank": nr.rank, "rigid": nr.rank == full and not nf.flexes,
                "rank_s": t1 - t0, "all_s": t2 - t0}
    rank = sparse_rank(list(matrix.rows), matrix.ncols, fw.field)
    t2 = time.perf_counter()
    res = infinitesimal_rigidity(fw)
    t3 = time.perf_counter()
    return {"rank": rank, "rigid": res.infinitesimally_rigid, "rank_s": t2 - t0,
            "all_s": t3 - t2}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=float, default=120.0)
    ap.add_argument("--quick", action="store_true", help="only n = 30 and n = 200 numerical")
    ap.add_argument("--n", type=int, action="append", help="only the rows of this n (repeatable)")
    args = ap.parse_args()
    rows = [(30, 10, False), (30, 10 ** 6, False), (100, 10, False), (100, 10 ** 6, False),
            (200, 10, False), (200, 10 ** 6, False), (200, 10, True), (200, 10 ** 6, True),
            (1000, 30, True), (1000, 10 ** 6, True)]  # |x| <= 10 has only 441 points
    if args.quick:
        rows = [r for r in rows if r[0] == 30 or (r[0] == 200 and r[2])]
    if args.n:
        rows = [r for r in rows if r[0] in args.n]
    print(f"{'n':>5} {'|x|<=':>8} {'kind':>9} | {'PyRigi rank':>11} {'inf_rigid':>9} | "
          f"{'ours rank':>9} {'analysis':>8} | {'speed-up':>8} answers")
    for n, size, numerical in rows:
        edges, pos = laman(n, size, seed=n + size)
        theirs = pyrigi(edges, pos, numerical, args.limit)
        mine = ours(edges, pos, numerical)
        if theirs is None:
            t_rank = t_rigid = f"> {args.limit:g}"
            speed, same = f"> {args.limit / mine['rank_s']:.0f}", "PyRigi timed out"
        else:
            t_rank, t_rigid = f"{theirs['rank_s']:.3f}", f"{theirs['rigid_s']:.3f}"
            speed = f"{theirs['rank_s'] / mine['rank_s']:.0f}x"
            same = "equal" if (theirs["rank"], theirs["rigid"]) == (mine["rank"], mine["rigid"]) \
                else f"DIFFER: PyRigi {theirs['rank']}/{theirs['rigid']}, ours {mine['rank']}/{mine['rigid']}"
        print(f"{n:>5} {size:>8} {'numerical' if numerical else 'exact':>9} | {t_rank:>11} "
              f"{t_rigid:>9} | {mine['rank_s']:>9.3f} {mine['all_s']:>8.3f} | {speed:>8} {same}",
              flush=True)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import pyrigi"], check=True)
    t1 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import pipeline.api, pipeline.rigidity.analysis"],
                   check=True)
    t2 = time.perf_counter()
    print(f"\nprocess start-up with the import: PyRigi {t1 - t0:.2f} s, flexion {t2 - t1:.2f} s")


if __name__ == "__main__":
    main()
