"""Benchmark of ``flexion batch`` (issue 14, sweep 1): throughput on local workers and the
per-case overhead of the pipeline over the raw CAS doing the same job, in the same run.

1. The job ``data/jobs/showcase_sweep.toml`` (1,000 perturbed frameworks, the local method)
   runs through :func:`pipeline.batch.run.run_batch` on a LocalCluster with ``--workers``
   workers into a fresh store: wall time (with the cluster's start-up), cases per second.
2. For a sample of the cases (``--sample``, spread over the three sweeps), the raw CAS job
   in two forms: the very Singular script of the local method (``local_germ_script``)
   written to a file, then ``Singular -q --no-warn -t FILE`` timed alone, one process per
   case (what a user scripting Singular by hand does, and what the method did before the
   workers kept their Singular); and all the sample's scripts, each as the body of a
   procedure as the kept process runs them, in one Singular process, whose wall time less
   that of an empty run is divided by the number of scripts (Singular's own work per case,
   start-up and library loading excluded).  Beside them the pipeline's time for the same
   case (the row's ``seconds``: reading the definition, building the system, writing the
   script to the worker's kept Singular, parsing its answer).

Run by hand (not a test)::

    .venv/bin/python benchmarks/bench_batch.py [--workers 2] [--sample 60]

Measured on this machine kind (2 cores; Singular 4.3.1; --workers 2, --sample 60; 2026-12-18,
the machine slower that day than on 2026-12-15, when one Singular process per case took 6.3 ms)::

    job data/jobs/showcase_sweep.toml: 1000 cases, 2 workers, statuses {'ok': 1000}
      wall time 11.75 s (with the cluster's start-up): 85.1 cases/s
      worker time per case (wall time x workers / cases): 23.5 ms
      per case, sample of 60 (mean; median):
        pipeline (the row's seconds)            11.5 ms; 10.5 ms
        raw Singular, one process per case      13.1 ms; 14.2 ms   pipeline over it: -12 %
        raw Singular, its own work in one        0.5 ms          pipeline over it: +2215 %

With a kept Singular per worker a case costs the pipeline less than a fresh Singular process
costs alone (before, with a process per case: +155 %).  Singular's own work on these small
cases is half a millisecond; the rest of the row's time is the pipeline's Python side (reading
the definition, building the system with exact rationals, writing the script: 3-6 ms in one
process) and two workers sharing two cores with the scheduler and this client.  The worker
time per case is twice the row's: Dask's own cost per task (about 3 ms for a task that does
nothing, on this machine, with the scheduler on the same two cores) and the cluster's start-up.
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


def raw_warm_seconds(cases: list, workdir: Path) -> float:
    """Singular's own time per script: the scripts of ``cases`` one after another in one
    process (each the body of a procedure, the libraries loaded once), less an empty run."""
    libraries, bodies = [], []
    for case in cases:
        script = local_germ_script(polynomial_system(from_dict(case.data, case.case_id)))
        lines = script.splitlines(keepends=True)
        libraries += [ln for ln in lines if ln.startswith("LIB ")]
        bodies.append("".join(ln for ln in lines if not ln.startswith("LIB ")))
    text = "".join(dict.fromkeys(libraries))
    for body in bodies:
        text += f"proc job()\n{{\n{body}}}\njob();\nkill job;\n"
    runs = {}
    for name, content in (("all", text), ("empty", "".join(dict.fromkeys(libraries)))):
        path = workdir / f"{name}.sing"
        path.write_text(content + "quit;\n")
        best = None
        for _ in range(3):
            t0 = time.perf_counter()
            subprocess.run(["Singular", "-q", "--no-warn", "-t", str(path)], check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            elapsed = time.perf_counter() - t0
            best = elapsed if best is None else min(best, elapsed)
        runs[name] = best
    return max(runs["all"] - runs["empty"], 0.0) / len(cases)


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
        warm = raw_warm_seconds(sample, Path(tmp))
    n = summary.done
    print(f"job {JOB.relative_to(REPO)}: {n} cases, {args.workers} workers, statuses "
          f"{summary.by_status}")
    print(f"  wall time {wall:.2f} s (with the cluster's start-up): {n / wall:.1f} cases/s")
    print(f"  worker time per case (wall time x workers / cases): "
          f"{wall * args.workers / n * 1000:.1f} ms")
    mo, mr = statistics.mean(ours), statistics.mean(raw)
    print(f"  per case, sample of {len(sample)} (mean; median):")
    print(f"    pipeline (the row's seconds)          {mo * 1000:6.1f} ms; "
          f"{statistics.median(ours) * 1000:.1f} ms")
    print(f"    raw Singular, one process per case    {mr * 1000:6.1f} ms; "
          f"{statistics.median(raw) * 1000:.1f} ms   pipeline over it: "
          f"{100 * (mo - mr) / mr:+.0f} %")
    print(f"    raw Singular, its own work in one     {warm * 1000:6.1f} ms          "
          f"pipeline over it: {100 * (mo - warm) / warm:+.0f} %" if warm > 0 else
          "    raw Singular, its own work in one process: below the resolution")


if __name__ == "__main__":
    main()
