"""Benchmark of ``flexion batch`` (issue 14, sweep 1): throughput on local workers and the
per-case overhead of the pipeline over the raw CAS doing the same job, in the same run.

1. The job ``data/jobs/showcase_sweep.toml`` (1,000 perturbed frameworks, the local method)
   runs through :func:`pipeline.batch.run.run_batch` on a LocalCluster with ``--workers``
   workers into a fresh store: wall time (with the cluster's start-up), cases per second.
2. For a sample of the cases (``--sample``, spread over the three sweeps), the raw CAS job:
   the very Singular script of the local method (``local_germ_script``) written to a file
   once, then ``Singular -q --no-warn -t FILE`` timed alone, one process per case as the
   method does.  Beside it the pipeline's time for the same case (the row's ``seconds``:
   reading the definition, building the system, writing and running the script, parsing).

Run by hand (not a test)::

    .venv/bin/python benchmarks/bench_batch.py [--workers 2] [--sample 60]

Measured on this machine kind (2 cores; Singular 4.3.1; --workers 2, --sample 60)::

    job data/jobs/showcase_sweep.toml: 1000 cases, 2 workers, statuses {'ok': 1000}
      wall time 9.64 s (with the cluster's start-up): 103.7 cases/s
      per case, sample of 60:   pipeline (row)   raw Singular   overhead
        mean                            16.0 ms         6.3 ms      155 %
        median                          15.2 ms         6.2 ms

Of the raw 6.3 ms, 5.5 ms is Singular's start-up (an empty script); the pipeline's own part is
reading the definition, building the system and formatting the script (about 3 ms in one
process), plus the two workers sharing two cores with the scheduler.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.api import from_dict, polynomial_system  # noqa: E402
from pipeline.backends.singular import local_germ_script  # noqa: E402
from pipeline.batch.jobfile import read_job  # noqa: E402
from pipeline.batch.run import run_batch  # noqa: E402
from pipeline.batch.store import ResultStore  # noqa: E402

JOB = REPO / "data" / "jobs" / "showcase_sweep.toml"


def raw_singular_seconds(case_data: dict, case_id: str, workdir: Path) -> float:
    """Wall time of Singular alone on the local method's script for this case."""
    script = local_germ_script(polynomial_system(from_dict(case_data, case_id)))
    path = workdir / "case.sing"
    path.write_text(script + "quit;\n")
    t0 = time.perf_counter()
    subprocess.run(["Singular", "-q", "--no-warn", "-t", str(path)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--sample", type=int, default=60, help="cases timed against raw Singular")
    args = ap.parse_args()
    job = read_job(JOB)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        with ResultStore(Path(tmp) / "results.sqlite") as store:
            summary = run_batch(job, store, workers=args.workers)
            rows = {r["case_id"]: r for r in store.rows(["case_id", "status", "seconds"])}
        wall = time.perf_counter() - t0
        step = max(1, len(job.cases) // args.sample)
        sample = job.cases[::step][:args.sample]
        raw, ours = [], []
        for case in sample:
            raw.append(raw_singular_seconds(case.data, case.case_id, Path(tmp)))
            ours.append(rows[case.case_id]["seconds"])
    n = summary.done
    print(f"job {JOB.relative_to(REPO)}: {n} cases, {args.workers} workers, statuses "
          f"{summary.by_status}")
    print(f"  wall time {wall:.2f} s (with the cluster's start-up): {n / wall:.1f} cases/s")
    print(f"  per case, sample of {len(sample)}:   pipeline (row)   raw Singular   overhead")
    mo, mr = statistics.mean(ours), statistics.mean(raw)
    print(f"    mean                        {mo * 1000:8.1f} ms    {mr * 1000:8.1f} ms   "
          f"{100 * (mo - mr) / mr:6.0f} %")
    print(f"    median                      {statistics.median(ours) * 1000:8.1f} ms    "
          f"{statistics.median(raw) * 1000:8.1f} ms")


if __name__ == "__main__":
    main()
