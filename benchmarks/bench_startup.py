"""Benchmark of start-up: the wall time of ``flexion order FILE --method local`` (a new
process, as a user runs it) against the raw Singular run of the same script in the same run.

Run by hand::

    .venv/bin/python benchmarks/bench_startup.py [--repeat N] [FILE ...]

Default: ``data/frameworks/triangle.toml`` and ``flat_triangle_sqrt2.toml`` (over Q(sqrt 2)),
7 repetitions; the table shows the median and the minimum of each column.  "overhead" is the
median of the command minus the median of the raw Singular run: the cost of Python, the
imports, reading the file and building the system.  The target is under 0.15 s for the whole
command on both files (issue 12; docs/architecture.md, "Start-up").  The command runs as users
run it, with Python's bytecode cache (the first run writes it; ``PYTHONDONTWRITEBYTECODE`` is
removed from the environment, since with it every start compiles the package again).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.api import load, polynomial_system  # noqa: E402
from pipeline.backends.singular import local_germ_script  # noqa: E402
from pipeline.texts.text import table  # noqa: E402

DEFAULT_FILES = ["data/frameworks/triangle.toml", "data/frameworks/flat_triangle_sqrt2.toml"]


ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def _wall(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=ENV)
    return time.perf_counter() - start


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*")
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    flexion = [sys.executable, "-m", "pipeline", "order", "--method", "local"]
    rows = []
    for f in args.files or DEFAULT_FILES:
        path = REPO / f if not Path(f).is_absolute() else Path(f)
        script = (local_germ_script(polynomial_system(load(path)))
                  + 'print("@@done");\nquit;\n')
        with tempfile.TemporaryDirectory() as tmp:
            sing = Path(tmp) / "job.sing"
            sing.write_text(script)
            raw = [_wall(["Singular", "-q", "--no-warn", "-t", str(sing)])
                   for _ in range(args.repeat)]
        _wall(flexion + [str(path)])  # writes the bytecode cache if it is missing
        cmd = [_wall(flexion + [str(path)]) for _ in range(args.repeat)]
        rows.append([Path(f).name, f"{statistics.median(cmd):.3f} ({min(cmd):.3f})",
                     f"{statistics.median(raw):.3f} ({min(raw):.3f})",
                     f"{statistics.median(cmd) - statistics.median(raw):.3f}"])
    print(table(rows, ["file", "flexion order --method local, s (min)", "raw Singular, s (min)",
                       "overhead, s"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
