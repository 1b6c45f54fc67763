"""Benchmark of the direct kinematics of a Stewart–Gough platform (issue 30, "Speed"):
``flexion sg solve`` against the raw back-ends doing the same job in the same run, a
parameter homotopy from a solved generic design, and (when it is on this machine)
Martyushev's elimination-template solver on the same design.

Run by hand::

    .venv/bin/python benchmarks/bench_sg_solve.py [--repeat 3] [--martyushev DIR]
                                                  [--martyushev-python PY]

Rows, on Dietmaier's design (``data/platforms/dietmaier_40_real.toml``):

- ``flexion sg solve --no-check``: the whole analysis (prepare, msolve over Q, the real
  poses, msolve over F_p for the multiplicities), exact;
- ``msolve -P 1`` alone on the same 9 equations (the raw CAS): exact;
- ``phcpy total degree`` alone (384 paths, one gamma): numerical;
- ``parameter homotopy``: the 40 solutions of a generic integer design (found once by the
  total-degree homotopy, not timed) tracked to Dietmaier's design along
  ``gamma (1 - t)^2 G + t^2 F`` (PHCpack's tracker through ``pipeline.backends.phc.track``):
  40 paths; the solver's own seconds and the wall time with the worker process;
- ``Martyushev 2025 (numpy)``: ``python/solver66.py`` of github.com/martyushev/fkSGP
  (E. Martyushev, "Forward kinematics of a general Stewart-Gough platform by elimination
  templates", Mech. Mach. Theory 215, 2025), run from ``--martyushev DIR`` (a fetched copy,
  not part of this repository) by ``--martyushev-python`` (an interpreter with numpy and
  scipy: scipy is no dependency of this project); all 40 complex solutions.

Columns: ``seconds`` (median of ``--repeat`` runs), ``solutions`` found over C, ``real``,
``exact`` (certified counts or numerical).  A solution of the numerical rows is a point whose
scaled residual is at most 1e-8 (the rule of ``flexion sg solve``'s cross-check), merged
within 1e-6.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.analyses.models import from_dict, load  # noqa: E402
from pipeline.analyses.protocol import run  # noqa: E402
from pipeline.analyses.sg_solve import SG_SOLVE, SolveOptions, numerical_counts, \
    prepare_solve  # noqa: E402
from pipeline.backends import msolve, phc  # noqa: E402
from pipeline.backends.msolve import parse_real_solutions  # noqa: E402

DIETMAIER = REPO / "data" / "platforms" / "dietmaier_40_real.toml"
GENERIC = {"name": "generic integer design",
           "base": [[0, 0, 0], [5, 1, -2], [1, 6, 3], [-4, 2, 1], [2, -3, 5], [-1, -5, -3]],
           "platform": [[1, 2, 0], [-2, 1, 1], [0, -3, 2], [3, 1, -1], [-1, 0, -2], [2, 2, 3]],
           "quaternion": [2, 1, -1, 3], "translation": [1, -2, 4]}


def scaled(prepared: dict) -> list[dict]:
    """The equations as phcpy gets them in ``flexion sg solve`` (largest coefficient 1)."""
    return [{e: complex(c / max(abs(v) for v in f.values())) for e, c in f.items()}
            for f in prepared["polys"]]


def as_raw(prepared: dict, runs: list[dict]) -> dict:
    return {"polys": [[[list(e), int(c)] for e, c in f.items()] for f in prepared["polys"]],
            "runs": runs}


def median_time(fn, repeat: int):
    out, times = None, []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def solutions_of(result, prepared) -> tuple[int, int]:
    """Distinct solutions and real ones among phcpy's endpoints (the cross-check's rule)."""
    finite = [[[float(z.real), float(z.imag)] for z in e.z] for e in result.finite()]
    raw = as_raw(prepared, [{"finite": finite, "kinds": result.kinds()}])
    count, real, _ = numerical_counts(raw)
    return count, real


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--martyushev", default="fkSGP",
                   help="a checkout of github.com/martyushev/fkSGP (its python/ folder)")
    p.add_argument("--page", default="",
                   help="also write the table into this page of the manual "
                        "(docs/measured/sg_solve.md)")
    p.add_argument("--martyushev-python", default=sys.executable,
                   help="a Python with numpy and scipy to run it (default this one)")
    args = p.parse_args()
    design = load(DIETMAIER)
    target = prepare_solve(design, SolveOptions())
    rows = []

    t, res = median_time(lambda: run(SG_SOLVE, design, SolveOptions(cross_check=False)),
                         args.repeat)
    rows.append(("flexion sg solve --no-check", t, res.complex_count, res.real_count, "exact"))
    t, (text, _) = median_time(lambda: msolve.solve_over_q(target["names"], target["polys"],
                                                           120), args.repeat)
    answer = parse_real_solutions(text, target["names"])
    rows.append(("msolve -P 1 alone", t, answer.degree, len(answer.boxes), "exact"))
    t, total = median_time(lambda: phc.solve(scaled(target), 9, timeout=300, seed=1),
                           args.repeat)
    count, real = solutions_of(total, target)
    rows.append((f"phcpy total degree ({total.paths} paths)", t, count, real, "numerical"))

    start = prepare_solve(from_dict(GENERIC), SolveOptions())
    start_run = phc.solve(scaled(start), 9, timeout=300, seed=1)
    raw = as_raw(start, [{"finite": [[[float(x.real), float(x.imag)] for x in e.z]
                                     for e in start_run.finite()],
                          "kinds": start_run.kinds()}])
    starts = _distinct_solutions(raw)
    count_start = len(starts)
    gamma = complex(np.cos(1.234), np.sin(1.234))
    t, tracked = median_time(lambda: phc.track([scaled(start), scaled(target)], 9, starts,
                                               [gamma], timeout=300), args.repeat)
    count, real = solutions_of(tracked, target)
    rows.append((f"parameter homotopy ({len(starts)} paths from the generic design; solver "
                 f"{tracked.seconds:.3f} s)", t, count, real, "numerical"))
    rows.append(_martyushev(Path(args.martyushev), args.martyushev_python, design,
                            args.repeat))

    print(f"Dietmaier's design; generic start design: {count_start} solutions found once by "
          f"the total-degree homotopy\n")
    print(f"{'method':<72} {'seconds':>9} {'solutions':>9} {'real':>5}  kind")
    for name, secs, n, r, kind in rows:
        s = "-" if secs is None else f"{secs:.3f}"
        print(f"{name:<72} {s:>9} {str(n):>9} {str(r):>5}  {kind}")
    if args.page:
        Path(args.page).write_text(_page(rows, args.repeat))
        print(f"\nwritten to {args.page}")
    return 0


def _page(rows: list[tuple], repeat: int) -> str:
    """The table as the manual's page (docs/measured/), with the date and the machine."""
    import datetime

    from scripts.record_method_times import machine

    lines = [f"Measured on {datetime.date.today().isoformat()} ({machine()}; median of {repeat} "
             "runs, Martyushev's of 10 times as many), written by "
             "`benchmarks/bench_sg_solve.py --page`:", "",
             "| method | seconds | solutions over C | real | kind |", "|---|---|---|---|---|"]
    for name, secs, n, r, kind in rows:
        lines.append(f"| {name} | {'-' if secs is None else f'{secs:.3f}'} | {n} | {r} | "
                     f"{kind} |")
    return "\n".join(lines) + "\n"


def _distinct_solutions(raw: dict) -> list[np.ndarray]:
    """The solutions among the endpoints of ``raw`` (the cross-check's residual and merge)."""
    from pipeline.analyses.sg_solve import _clusters

    return [z for found, _ in _clusters(raw) for z, _ in found]


MARTYUSHEV_SCRIPT = """
import importlib, json, statistics, sys, time, types
import numpy as np
folder, repeat = sys.argv[1], int(sys.argv[2])
package = types.ModuleType("fksgp")          # its python/__init__.py is not run (it imports
package.__path__ = [folder + "/python"]      # the demo, which needs Python 3.12)
sys.modules["fksgp"] = package
solver66 = importlib.import_module("fksgp.solver66").solver66
data = json.loads(sys.stdin.read())
X, x, L = (np.array(data[k]) for k in ("X", "x", "L"))
times = []
for _ in range(repeat):
    t = time.perf_counter()
    Rt, err = solver66(X, x, L, 0)
    times.append(time.perf_counter() - t)
real, _ = solver66(X, x, L, 1)
print(json.dumps({"seconds": statistics.median(times), "all": int(Rt.shape[0]),
                  "real": int(real.shape[0]), "err": float(max(err))}))
"""


def _martyushev(folder: Path, python: str, design, repeat: int) -> tuple:
    """Martyushev's ``solver66`` on the same design, run by ``python`` (an interpreter with
    numpy and scipy) from the fetched copy ``folder``: its median time over ``10 * repeat``
    calls in that process (it is fast), all complex solutions and the real ones."""
    import json
    import subprocess

    name = "Martyushev 2025 (numpy, elimination template)"
    X = np.array([[float(c.constant_value()) for c in b] for b in design.base])
    x = np.array([[float(c.constant_value()) for c in q] for q in design.platform])
    L = [float(v.constant_value()) for v in design.legs2]
    # its convention: the first attachment points at the origins (both frames moved)
    X, x = X - X[0], x - x[0]
    if not (folder / "python" / "solver66.py").is_file():
        return (f"{name}: not run (no copy at {folder})"[:72], None, "-", "-", "numerical")
    try:
        out = subprocess.run([python, "-c", MARTYUSHEV_SCRIPT, str(folder), str(10 * repeat)],
                             input=json.dumps({"X": X.tolist(), "x": x.tolist(), "L": L}),
                             capture_output=True, text=True, timeout=600, check=True)
        res = json.loads(out.stdout)
    except (OSError, subprocess.SubprocessError, ValueError) as e:
        return (f"{name}: not run ({type(e).__name__})"[:72], None, "-", "-", "numerical")
    return (f"{name}; largest error {res['err']:.1e}", res["seconds"], res["all"],
            res["real"], "numerical")


if __name__ == "__main__":
    sys.exit(main())
