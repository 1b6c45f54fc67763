"""Benchmark of ``flexion order`` on families of frameworks (issue 12): random Laman
frameworks, nested flat triangles, collinear chains and random 3-D frameworks, each method with
the Henneberg peel (the default), ``local`` also on the whole system, and the raw Singular run
of the same job beside them.

Run by hand::

    .venv/bin/python benchmarks/bench_families.py [--methods local,dual] [--whole local]
                                                  [--timeout S]
                                                  [--families laman,nested,chain,3d]

Cases (``pipeline.frameworks.families``; fixed seeds, so every run measures the same
frameworks):

- ``laman n``: ``random_henneberg(n, 2, seed=n, size=50, edge_split=0.5)``, unpinned: half of
  the steps are Henneberg type II (edge splits), so only part of the framework peels;
  n = 4, 6, 8, 12, 24, 60;
- ``nested d``: ``nested_flat_triangles(d)``, multiplicity 2^d, d = 1..6;
- ``chain n``: ``collinear_chain(n)``, multiplicity 2^(n-2), n = 4, 8, 12, 20;
- ``3d n``: ``random_henneberg(n, 3, seed=n, size=50, edge_split=0.5)``, n = 5, 10, 20.

Columns: ``peel`` (points removed / factor); each method's answer (multiplicity, ``inf``, or
why it has none) and its time in this process (``pipeline.api.flexion_order``, reading and
building included, interpreter start-up excluded: ``bench_startup.py`` measures that);
``M whole`` the same without the peel, for each method M of ``--whole`` (default
``local``); ``raw core`` and ``raw whole`` a hand-written
Singular script (X to the origin, ordering ``ds``, ``vdim(std(I))``, as in
``bench_order.py``) on the core's system and on the whole system, timed from start to end of
the Singular process.  Every method and raw run has the limit ``--timeout`` (default 30 s).
``expected``: the family's multiplicity where it is known (the families' docstrings: for the
nested triangles from the touching circles of each level, for the chains from the peel
theorem itself, checked against the full computation up to 7 points by the test suite); a
cell that differs from it, or two answers that differ, are listed under the table.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "benchmarks"))

import bench_order  # noqa: E402

from pipeline.api import flexion_order, from_dict  # noqa: E402
from pipeline.frameworks.families import collinear_chain, nested_flat_triangles, random_henneberg  # noqa: E402
from pipeline.frameworks.peel import henneberg_peel  # noqa: E402
from pipeline.frameworks.system import framework_system  # noqa: E402
from pipeline.texts.text import table  # noqa: E402

FAMILIES = ("laman", "nested", "chain", "3d")


def cases(families: tuple[str, ...]) -> list[tuple[str, dict[str, Any], int | None]]:
    """(label, definition data, expected multiplicity or None) per case."""
    out: list[tuple[str, dict[str, Any], int | None]] = []
    if "laman" in families:
        out += [(f"laman {n}", random_henneberg(n, 2, n, size=50, edge_split=0.5), None)
                for n in (4, 6, 8, 12, 24, 60)]
    if "nested" in families:
        out += [(f"nested {d}", nested_flat_triangles(d), 2 ** d) for d in range(1, 7)]
    if "chain" in families:
        out += [(f"chain {n}", collinear_chain(n), 2 ** (n - 2)) for n in (4, 8, 12, 20)]
    if "3d" in families:
        out += [(f"3d {n}", random_henneberg(n, 3, n, size=50, edge_split=0.5), None)
                for n in (5, 10, 20)]
    return out


def method_cell(fw: Any, method: str, timeout: float, peel: bool) -> tuple[str, Any]:
    """The method's answer and time as a cell, and the answer (multiplicity, "inf" or None)."""
    start = time.perf_counter()
    res = flexion_order(fw, method, timeout, peel=peel)
    seconds = time.perf_counter() - start
    (m,) = res.methods
    if not m.answered:
        return f"{m.status} ({seconds:.2f} s)", None
    answer = "inf" if m.infinite else m.multiplicity
    return f"{answer} ({seconds:.2f} s)", answer


def raw_cell(system: Any) -> tuple[str, Any]:
    run = bench_order.raw_local(system)
    if not run.ok:
        return run.status, None
    answer: Any = int(run.answer.split()[-1])
    answer = "inf" if answer == -1 else answer  # vdim -1: the germ is not 0-dimensional
    return f"{answer} ({run.seconds:.2f} s)", answer


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--methods", default="local,dual")
    ap.add_argument("--whole", default="local",
                    help="methods also run on the whole system (--no-peel)")
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--families", default=",".join(FAMILIES))
    args = ap.parse_args(argv)
    methods = args.methods.split(",")
    whole = [m for m in args.whole.split(",") if m]
    bench_order.CAS_TIMEOUT = args.timeout
    rows, problems = [], []
    for label, data, expected in cases(tuple(args.families.split(","))):
        fw = from_dict(data, label)
        peel = henneberg_peel(fw)
        row = [label, str(len(fw.points)), f"{len(peel.peeled)} / {peel.factor}",
               "-" if expected is None else str(expected)]
        answers = {}
        for method in methods:
            cell, answers[method] = method_cell(fw, method, args.timeout, True)
            row.append(cell)
        for method in whole:
            cell, answers[f"{method} whole"] = method_cell(fw, method, args.timeout, False)
            row.append(cell)
        core_raw, core_answer = raw_cell(framework_system(peel.core))
        row.append(core_raw)
        whole_raw, answers["raw whole"] = raw_cell(framework_system(fw))
        row.append(whole_raw)
        if core_answer is not None:  # the peel theorem lifts "inf" to "inf"
            answers["raw core x factor"] = (core_answer * peel.factor
                                            if isinstance(core_answer, int) else core_answer)
        given = {k: v for k, v in answers.items() if v is not None}
        if len(set(given.values())) > 1:
            problems.append(f"{label}: answers differ: {given}")
        if expected is not None and any(v != expected for v in given.values()):
            problems.append(f"{label}: expected {expected}, got {given}")
        rows.append(row)
        print(f"  {label} done", file=sys.stderr, flush=True)
    head = (["case", "points", "peel (removed / factor)", "expected"] + methods
            + [f"{m} whole" for m in whole] + ["raw core", "raw whole"])
    print(table(rows, head))
    print("\n".join(problems) if problems else "every answer agrees (and with the expected value)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
