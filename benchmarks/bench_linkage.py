"""Benchmark of ``flexion linkage``: seconds per seed-000 example, reduced method against the
direct elimination of every higher jet (the definition of K^k, the baseline), same run.

Run by hand::

    .venv/bin/python benchmarks/bench_linkage.py [--order K] [--timeout S] [FILE ...]

Default: every ``data/linkages/*.toml`` and ``data/cspaces/*.toml``, ``--order 4`` (the command's default),
``--timeout 120``.  Each cell is the wall time of the analysis (Singular included) and the
status; both methods stop at the first order where the cones stop shrinking.  The rank strata
column is the part of the reduced run spent on the strata C^K L_s.  Constraint-equation files
have only the direct computation (there is no loop to reduce).  Files with symbolic
parameters run to their highest published cone (one method: the parametric computation has no
reduced form), unless files are named on the command line.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.io.cspace_file import load_cspace  # noqa: E402
from pipeline.io.linkage_file import load_linkage  # noqa: E402
from pipeline.kinematics.cones import linkage_analysis  # noqa: E402
from pipeline.kinematics.cspace import cspace_analysis  # noqa: E402
from pipeline.texts.text import table  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*")
    ap.add_argument("--order", type=int, default=4)
    ap.add_argument("--timeout", type=float, default=120.0)
    args = ap.parse_args()
    files = args.files or sorted(
        [str(p) for p in (REPO / "data" / "linkages").glob("*.toml")]
        + [str(p) for p in (REPO / "data" / "cspaces").glob("*.toml")])
    rows = []
    for f in files:
        if "/cspaces/" in f:
            cs = load_cspace(f)
            start = time.perf_counter()
            r = cspace_analysis(cs, args.order, args.timeout)
            rows.append([Path(f).name, str(cs.n), "-", f"{r.strata_seconds:.2f}",
                         f"{r.status} kappa={r.kappa} ({time.perf_counter() - start:.2f})"])
        else:
            lk = load_linkage(f)
            row = [Path(f).name, str(lk.n)]
            # symbolic parameters: up to the published order (K^3 of the 7R alone takes ~50 s)
            order = (max((c.order for c in lk.expect.cones), default=args.order)
                     if lk.parameters and lk.expect and not args.files else args.order)
            if order != args.order:
                row[0] += f" (order {order})"
            for method in ("reduced", "direct"):
                start = time.perf_counter()
                r = linkage_analysis(lk, order, args.timeout, method=method)
                row.append(f"{r.status} kappa={r.kappa} ({time.perf_counter() - start:.2f})")
                if method == "reduced":
                    row.append(f"{r.strata_seconds:.2f}")
            rows.append(row)
        print(f"  done {Path(f).name}", file=sys.stderr, flush=True)
    print(table(rows, ["file", "unknowns", "reduced (s)", "of which rank strata (s)",
                       "direct = raw elimination (s)"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
