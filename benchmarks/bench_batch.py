"""Benchmark of ``flexion batch`` (issue 14, sweep 1): throughput on local workers and the
per-case overhead of the pipeline over the raw CAS doing the same job, in the same run.

1. The job ``data/jobs/showcase_sweep.toml`` (1,000 perturbed frameworks, the local method)
   runs through :func:`pipeline.batch.run.run_batch` on a LocalCluster with ``--workers``
   workers into a fresh store: wall time (with the cluster's start-up), cases per second.
2. For a sample of the cases (``--sample``, spread over the three sweeps), per template, the
   raw CAS job in two forms: the very Singular script of the local method
   (``local_germ_script``) written to a file, then ``Singular -q --no-warn -t FILE`` timed
   alone (the best of 3), one process per case (what a user scripting Singular by hand does,
   and what the method did before the workers kept their Singular); and all the scripts as a
   new kept process receives them (``session_text``) in one Singular process, whose wall time
   less that of loading the libraries alone is divided by the number of scripts (Singular's
   own work per case, start-up and library loading excluded; the best of 3).  Beside them the pipeline's time for the same
   case (the row's ``seconds``: reading the definition, building the system, writing the
   script to the worker's kept Singular, parsing its answer).

Run by hand (not a test)::

    .venv/bin/python benchmarks/bench_batch.py [--workers 2] [--sample 60]

Measured on this machine kind (2 cores; Singular 4.3.1; --workers 2, --sample 60;
2026-12-18)::

    job data/jobs/showcase_sweep.toml: 1000 cases, 2 workers, statuses {'ok': 1000}
      wall time 8.32 s (with the cluster's start-up): 120.2 cases/s
      worker time per case (wall time x workers / cases): 16.6 ms
      per case, means over a sample (ms; 'over': how much longer the pipeline takes):
        template             cases  pipeline  fresh Singular   over  Singular own work    over
        flat_triangle           25       6.5             7.6   -14%               0.28 +2240 %
        double_watt_guided      19       9.8             8.4   +17%               0.47 +1992 %
        k33_plus_edge           16      10.0             8.9   +11%               0.91  +996 %
        all                     60       8.5             8.2    +3%               0.51 +1550 %

With a kept Singular per worker a case costs the pipeline about what a fresh Singular process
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
from pipeline.backends.singular_session import session_text, split_libraries  # noqa: E402
from pipeline.batch.jobfile import read_job  # noqa: E402
from pipeline.batch.run import run_batch  # noqa: E402
from pipeline.batch.store import ResultStore  # noqa: E402

JOB = REPO / "data" / "jobs" / "showcase_sweep.toml"


def raw_singular_seconds(case_data: dict, case_id: str, workdir: Path) -> float:
    """Wall time of a fresh Singular process alone on the local method's script for this
    case (the best of 3)."""
    script = local_germ_script(polynomial_system(from_dict(case_data, case_id)))
    path = workdir / "case.sing"
    path.write_text(script + 'print("@@done");\nquit;\n')
    return min(_singular_seconds(path) for _ in range(3))


def raw_warm_seconds(cases: list, workdir: Path) -> float:
    """Singular's time per script in one process: all that a new kept process receives for
    the scripts of ``cases`` (``session_text``: each script the body of a procedure, the
    libraries loaded once, the reset after each) run by Singular from a file, less a run of
    the libraries alone; the best of 3."""
    scripts = [local_germ_script(polynomial_system(from_dict(c.data, c.case_id))) for c in cases]
    libraries = "".join(dict.fromkeys(lib + "\n" for s in scripts for lib in split_libraries(s)[0]))
    best = {}
    for name, content in (("all", session_text(scripts)), ("libraries", libraries)):
        path = workdir / f"{name}.sing"
        path.write_text(content + "quit;\n")
        for _ in range(3):
            seconds = _singular_seconds(path)
            best[name] = min(best.get(name, seconds), seconds)
    return max(best["all"] - best["libraries"], 0.0) / len(cases)


def _singular_seconds(path: Path) -> float:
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
    groups: dict[str, list] = {}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        with ResultStore(Path(tmp) / "results.sqlite") as store:
            summary = run_batch(job, store, workers=args.workers)
            rows = {r["case_id"]: r for r in store.rows(["case_id", "status", "seconds"])}
        wall = time.perf_counter() - t0
        step = max(1, len(job.cases) // args.sample)
        for case in job.cases[::step][:args.sample]:
            groups.setdefault(Path(case.case_id.split("#")[0]).stem, []).append(case)
        table = []
        for name, cases in [*groups.items(), ("all", [c for g in groups.values() for c in g])]:
            ours = statistics.mean(rows[c.case_id]["seconds"] for c in cases)
            fresh = statistics.mean(raw_singular_seconds(c.data, c.case_id, Path(tmp))
                                    for c in cases)
            table.append((name, len(cases), ours, fresh, raw_warm_seconds(cases, Path(tmp))))
    n = summary.done
    print(f"job {JOB.relative_to(REPO)}: {n} cases, {args.workers} workers, statuses "
          f"{summary.by_status}")
    print(f"  wall time {wall:.2f} s (with the cluster's start-up): {n / wall:.1f} cases/s")
    print(f"  worker time per case (wall time x workers / cases): "
          f"{wall * args.workers / n * 1000:.1f} ms")
    print("  per case, means over a sample (ms; 'over': how much longer the pipeline takes):")
    print(f"    {'template':<20} {'cases':>5} {'pipeline':>9} {'fresh Singular':>15} {'over':>6}"
          f" {'Singular own work':>18} {'over':>7}")
    for name, count, ours, fresh, warm in table:
        over_warm = f"{100 * (ours - warm) / warm:+.0f} %" if warm > 0 else "-"
        print(f"    {name:<20} {count:>5} {ours * 1000:>9.1f} {fresh * 1000:>15.1f} "
              f"{100 * (ours - fresh) / fresh:>+5.0f}% {warm * 1000:>18.2f} {over_warm:>7}")


if __name__ == "__main__":
    main()
