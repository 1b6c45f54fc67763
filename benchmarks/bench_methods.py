"""Benchmark of every method of ``flexion order`` per data file: seconds, and the answer.

Run by hand::

    .venv/bin/python benchmarks/bench_methods.py [--methods local,global,...] [--repeat N]
                                                 [--depths 1,2,3,4] [FILE ...]

Default: every ``data/frameworks/*.toml`` plus the nested flat triangles of depth 1..4
(``pipeline.frameworks.families``), every method, ``--repeat 1`` (the median of N runs is printed).
Each cell is ``answer (seconds)`` as measured by ``pipeline.methods.registry.run_method`` in this
process (system built once per file, not timed).  Answers: the multiplicity, ``inf``, or the
status of a method that did not answer.

Raw baselines in the same run, for the numerical methods: ``phc 1 solve`` is one phcpy
total-degree solve of the unperturbed system (square systems only), the unit the
perturbation count (6 solves) and the local dimension test (3 solves) are made of.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.backends import phc  # noqa: E402
from pipeline.frameworks.families import nested_flat_triangles  # noqa: E402
from pipeline.frameworks.system import framework_system  # noqa: E402
from pipeline.io.framework_file import framework_from_dict, load_framework  # noqa: E402
from pipeline.methods.registry import METHODS, run_method  # noqa: E402
from pipeline.texts.text import table  # noqa: E402
from pipeline.systems.floatsystem import float_system  # noqa: E402


def cell(method: str, system, repeat: int, timeout: float) -> str:
    times, answer = [], ""
    for _ in range(repeat):
        start = time.perf_counter()
        r = run_method(method, system, timeout)
        times.append(time.perf_counter() - start)
        if not r.answered:
            answer = r.status
            break
        answer = "inf" if r.infinite else str(r.multiplicity)
    return f"{answer} ({statistics.median(times):.2f})"


def raw_phc(system, timeout: float) -> str:
    fs = float_system(system)
    if len(fs.polys) != fs.m:
        return "-"
    start = time.perf_counter()
    try:
        res = phc.solve(list(fs.polys), fs.m, timeout=timeout)
    except Exception as e:  # noqa: BLE001 - a benchmark reports, it does not stop
        return type(e).__name__
    return f"{res.paths} paths ({time.perf_counter() - start:.2f})"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*")
    ap.add_argument("--methods", default=",".join(METHODS))
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--depths", default="1,2,3,4")
    ap.add_argument("--timeout", type=float, default=300.0)
    args = ap.parse_args()
    methods = [m for m in args.methods.split(",") if m]
    cases = []
    files = args.files or sorted(str(p) for p in (REPO / "data" / "frameworks").glob("*.toml"))
    for f in files:
        cases.append((Path(f).name, framework_system(load_framework(f))))
    for d in [int(x) for x in args.depths.split(",") if x]:
        cases.append((f"nested triangles {d}",
                      framework_system(framework_from_dict(nested_flat_triangles(d)))))
    rows = []
    for name, system in cases:
        row = [name, str(system.m)] + [cell(m, system, args.repeat, args.timeout) for m in methods]
        row.append(raw_phc(system, args.timeout))
        rows.append(row)
        print(f"  done {name}", file=sys.stderr, flush=True)
    print(table(rows, ["case", "unknowns"] + [f"{m} (s)" for m in methods] + ["phc 1 solve (s)"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
