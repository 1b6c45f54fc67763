"""Summary of a batch store of 3-RPR hierarchy rows (``flexion batch`` with kind
``hierarchy``, e.g. ``data/jobs/rpr_real_points_sweep.toml``): the distribution of the first
finite level's points and real points, the rows without a count and why, the times, and the
designs with the most real points, as Markdown tables for ``docs/rpr_v3_study.md``.

Run by hand::

    .venv/bin/python studies/rpr_sweep_summary.py STORE [--top 5]
"""

from __future__ import annotations

import argparse
import collections
import statistics
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.batch.store import ResultStore  # noqa: E402


def _design(row: dict) -> str:
    d = row["input"]
    pts = lambda ps: ", ".join(f"({x},{y})" for x, y in ps)  # noqa: E731
    return f"base {pts(d['base'])}; platform {pts(d['platform'])}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("store")
    ap.add_argument("--top", type=int, default=5)
    args = ap.parse_args()
    with ResultStore(args.store) as store:
        rows = [r for r in store.rows() if r["analysis"].startswith("hierarchy")]
    counted = [r for r in rows if r["answer"].get("real_points") is not None]
    print(f"{len(rows)} rows, {len(counted)} with a real count; statuses "
          f"{dict(collections.Counter(r['status'] for r in rows))}")
    disagree = [r for r in counted if r["answer"]["real_points"] != r["answer"]["real_points_sympy"]]
    print(f"rows whose two exact counts differ: {len(disagree)}\n")
    table = collections.Counter((r["answer"]["points"], r["answer"]["real_points"])
                                for r in counted)
    reals = sorted({k[1] for k in table})
    points = sorted({k[0] for k in table}, reverse=True)
    print("| points off the line \\ real | " + " | ".join(map(str, reals)) + " | all |")
    print("|---" * (len(reals) + 2) + "|")
    for n in points:
        cells = [str(table.get((n, r), "")) for r in reals]
        print(f"| {n} | " + " | ".join(cells) + f" | {sum(table[(n, r)] for r in reals)} |")
    print("| all | " + " | ".join(str(sum(table[(n, r)] for n in points)) for r in reals)
          + f" | {len(counted)} |\n")
    rest = collections.Counter()
    for r in rows:
        if r["answer"].get("real_points") is not None:
            continue
        a = r["answer"]
        why = (r["status"] if r["status"] != "ok" else
               "no finite level among V_1..V_3" if a.get("finite_level") is None else
               "finite, real points not counted")
        rest[why] += 1
    print("| without a count | rows |\n|---|---|")
    for why, k in rest.most_common():
        print(f"| {why} | {k} |")
    secs = [r["seconds"] for r in rows]
    print(f"\nseconds per row: median {statistics.median(secs):.2f}, mean "
          f"{statistics.mean(secs):.2f}, max {max(secs):.1f}, total {sum(secs):.0f}\n")
    best = sorted(counted, key=lambda r: (-r["answer"]["real_points"], r["case_id"]))[:args.top]
    print("| case | points | real | design |\n|---|---|---|---|")
    for r in best:
        print(f"| {r['case_id'].split('#')[-1]} | {r['answer']['points']} | "
              f"{r['answer']['real_points']} | {_design(r)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
