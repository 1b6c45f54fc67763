#!/usr/bin/env python3
"""Write the measured tables of the sweep near Dietmaier's design (``data/jobs/
dietmaier_sweep.toml``) from its store into the manual, ``docs/measured/platform_sweep.md``:
per perturbation, how many copies have each number of real realizations, how many have all
40 complex ones simple, and the statuses; with the date, the machine and the wall time.

    time .venv/bin/flexion batch data/jobs/dietmaier_sweep.toml --out sweep --workers 1
    .venv/bin/python scripts/platform_sweep_report.py sweep/results.sqlite --seconds 900

Run it again when the job or msolve changes; review the diff.
"""

from __future__ import annotations

import argparse
import datetime
import json
import sqlite3
import sys
from collections import Counter
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.batch.jobfile import read_job  # noqa: E402
from scripts.record_method_times import machine  # noqa: E402

JOB = REPO / "data" / "jobs" / "dietmaier_sweep.toml"


def rows_by_sweep(store: Path) -> dict[int | None, list[dict]]:
    """The store's sg-solve rows, by sweep index (None: the template itself)."""
    out: dict[int | None, list[dict]] = {}
    with sqlite3.connect(f"file:{store}?mode=ro", uri=True) as db:
        for case_id, status, answer in db.execute(
                "SELECT case_id, status, answer FROM results WHERE analysis LIKE 'sg-solve%'"):
            sweep = int(case_id.rsplit("#", 1)[1].split(".")[0]) if "#" in case_id else None
            out.setdefault(sweep, []).append({"status": status,
                                              **json.loads(answer or "{}")})
    return out


def table(perturbations: list[str], rows: dict[int | None, list[dict]]) -> str:
    """The Markdown table of the module docstring."""
    lines = ["| each coordinate moved by at most | copies | real realizations: copies | "
             "40 over C | all simple | statuses |", "|---|---|---|---|---|---|"]
    for i, perturb in [(None, "0 (the design itself)")] + list(enumerate(perturbations)):
        got = rows.get(i, [])
        reals = Counter(r.get("real_count") for r in got if r["status"] == "ok")
        spread = ", ".join(f"{k}: {v}" for k, v in sorted(reals.items(), reverse=True))
        complex40 = sum(1 for r in got if r.get("complex_count") == 40)
        simple = sum(1 for r in got if r.get("all_simple") is True)
        statuses = ", ".join(f"{k} {v}" for k, v in sorted(Counter(r["status"] for r in got)
                                                          .items()))
        lines.append(f"| {perturb} | {len(got)} | {spread} | {complex40} | {simple} | "
                     f"{statuses} |")
    return "\n".join(lines)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("store", help="the results.sqlite of the run of data/jobs/dietmaier_sweep.toml")
    p.add_argument("--seconds", type=float, default=None, help="the run's wall time")
    p.add_argument("--page", default=str(REPO / "docs" / "measured" / "platform_sweep.md"))
    args = p.parse_args()
    job = read_job(JOB)
    data = __import__("tomllib").loads(JOB.read_text())
    perturbations = [s["perturb"] for s in data["sweeps"]]
    rows = rows_by_sweep(Path(args.store))
    took = f", {args.seconds / 60:.1f} min wall time" if args.seconds else ""
    page = (f"Measured on {datetime.date.today().isoformat()} ({machine()}{took}; "
            f"{len(job.cases)} cases, one worker), written by "
            "`scripts/platform_sweep_report.py`:\n\n" + table(perturbations, rows) + "\n")
    Path(args.page).write_text(page)
    print(page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
