"""What Singular's modular algorithms gain for the global methods (issue 12, part 2): the same
job over Q done by the plain algorithm and by its modular variant, on the cores of generic
Laman frameworks (the systems on which ``global``, ``global-m2`` and ``uresultant`` time out).

Run by hand::

    .venv/bin/python benchmarks/bench_singular_modular.py [--timeout S] [--sizes 6,8] [--whole]

Cases: ``laman n`` as in ``bench_families.py`` (``random_henneberg(n, 2, seed=n, size=50,
edge_split=0.5)``), the core left by the Henneberg peel (with ``--whole`` the whole
framework, as the global methods see it with ``--no-peel``), in the global ring of the global
methods (``bench_order.singular_global_header``: ordering ``dp`` over Q, I and the maximal
ideal mX of X).  Each column is one hand-written Singular script, timed from start to end of
the Singular process (``bench_order.run_cas``; the limit is ``--timeout``, default 120 s):

- ``std``: ``vdim(std(I))``, the number of zeros of I with multiplicity (the plain Buchberger
  algorithm over Q);
- ``modStd``: ``vdim(modStd(I))`` (``modstd.lib``: the same basis from bases modulo primes,
  lifted by Chinese remaindering and rational reconstruction, with its final test);
- ``sat``: ``vdim(std(sat(I, mX)[1]))`` (``elim.lib``; Singular 4.3 returns the list (ideal, exponent)), the saturation step of the seed's 3-step
  algorithm (method ``global``); the multiplicity at X is ``std - sat``;
- ``assPrimes``: ``size(assPrimes(I))`` (``assprimeszerodim.lib``: the associated primes of a
  zero-dimensional ideal by modular methods; the decomposition that ``global`` gets from
  ``primdecGTZ``, without the primary components).

The answers of ``std`` and ``modStd`` must agree (the same ideal); the table says so.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "benchmarks"))

import bench_order  # noqa: E402

from pipeline.api import from_dict  # noqa: E402
from pipeline.frameworks.families import random_henneberg  # noqa: E402
from pipeline.frameworks.peel import henneberg_peel  # noqa: E402
from pipeline.frameworks.system import framework_system  # noqa: E402
from pipeline.texts.text import table  # noqa: E402

JOBS = {
    "std": ('LIB "elim.lib";\n', 'print("@@answer " + string(vdim(std(I))));\n'),
    "modStd": ('LIB "modstd.lib";\n', 'print("@@answer " + string(vdim(modStd(I))));\n'),
    "sat": ('LIB "elim.lib";\n', 'list S = sat(I, mX);\nprint("@@answer " + string(vdim(std(S[1]))));\n'),
    "assPrimes": ('LIB "assprimeszerodim.lib";\n',
                  'print("@@answer " + string(size(assPrimes(I))));\n'),
}


def cell(run: bench_order.Run) -> str:
    if not run.ok:
        return run.status
    return f"{run.answer} ({run.seconds:.2f} s)"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--sizes", default="6,8")
    ap.add_argument("--whole", action="store_true",
                    help="the whole framework's system instead of the core of the peel")
    args = ap.parse_args(argv)
    bench_order.CAS_TIMEOUT = args.timeout
    rows, disagree = [], []
    for n in (int(x) for x in args.sizes.split(",")):
        fw = from_dict(random_henneberg(n, 2, seed=n, size=50, edge_split=0.5))
        core = fw if args.whole else henneberg_peel(fw).core
        system = framework_system(core)
        header = bench_order.singular_global_header(system)
        runs = {name: bench_order.run_cas(bench_order.SINGULAR,
                                          lib + header + job + "quit;\n", ".sing",
                                          bench_order.SINGULAR_ERROR)
                for name, (lib, job) in JOBS.items()}
        rows.append([f"laman {n}" + (" whole" if args.whole else ""), str(len(core.points)),
                     str(system.m)]
                    + [cell(r) for r in runs.values()])
        if runs["std"].ok and runs["modStd"].ok and runs["std"].answer != runs["modStd"].answer:
            disagree.append(f"laman {n}: std {runs['std'].answer}, modStd "
                            f"{runs['modStd'].answer}")
        print(f"  laman {n} done", file=sys.stderr)
    print(table(rows, ["case", "core points", "unknowns"] + list(JOBS)))
    print("\n".join(disagree) if disagree else "std and modStd agree wherever both answered")
    return 1 if disagree else 0


if __name__ == "__main__":
    sys.exit(main())
