"""Benchmark of ``flexion order``: where the time goes, and how our CAS runs compare with
hand-written ones.

Run by hand from anywhere (paths are taken relative to the repository)::

    .venv/bin/python benchmarks/bench_order.py [--methods local,global,global-m2]
                                               [--repeat N] [FILE ...]

Default: every ``data/frameworks/*.toml``, all three methods, ``--repeat 3``.  Every
measurement is repeated N times and the median is reported; a measurement that fails (time
limit, CAS error) is not repeated.  For each data file and each method:

whole command
    ``.venv/bin/flexion order FILE --method M --timeout 300`` as a subprocess, wall time
    (interpreter start-up included).
start-up
    ``.venv/bin/python -c "import pipeline.cli"`` as a subprocess, wall time.
build
    ``pipeline.io.framework_file.load_framework`` + ``pipeline.frameworks.system.framework_system`` in this
    process (``time.perf_counter``), after a first untimed build: lazy imports are warm
    (for a file with radicals the command imports sympy, about 0.3 s, which only
    ``whole command`` sees).
CAS in pipeline
    the back-end function of the method (``singular.local_germ``,
    ``singular.global_multiplicity``, ``macaulay2.global_multiplicity``) with a 300 s limit;
    the wall time of its subprocess (``CasOutput.seconds``: from start to end of the CAS
    process, script generation and parsing excluded).
raw CAS
    a script written here, by hand, that does the same job on the same ideal without
    ``m2scripts/``, run with the same kind of timer (start to end of the CAS process):

    - ``local``: Singular, ring ``0`` (or ``(0,a)`` with minpoly), X moved to the origin,
      ring with ordering ``ds``, ``vdim(std(I))``;
    - ``global``: Singular, ``primdecGTZ(I)`` in the ring of the pipeline (over a number
      field the generator ``a`` is a variable and its minimal polynomial a generator of I).
      For a positive-dimensional ideal (``dim I > 0``, decided by a separate, untimed
      ``dim(std(I))`` run) primdecGTZ can take 8 minutes, so the raw run is
      ``sat(I, mX)`` instead: such cells are marked ``*``;
    - ``global-m2``: Macaulay2, ``J = saturate(I, mX)``, then
      ``primaryDecomposition saturate(I, J)``.  As in the pipeline, the decomposition is
      skipped when X is not isolated (J vanishes at X): such cells are marked ``+``.

ratio
    CAS in pipeline / raw CAS.

Singular runs as ``Singular -q --no-warn -t FILE``; it keeps exit status 0 after an error,
so a line starting with ``"   ? "`` on stdout counts as a failure.  Macaulay2 runs as
``M2 --script FILE``.  The raw scripts print their answer (a line ``@@answer ...``), which is
checked against the pipeline's answer; a difference is listed under the table.

The machine may have few cores and the CAS timings are noisy: use the median of several
repeats and read ratios of runs of a few hundredths of a second with care.
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from pipeline.backends import macaulay2, singular  # noqa: E402
from pipeline.backends.runner import CasError, CasTimeout  # noqa: E402
from pipeline.frameworks.system import framework_system  # noqa: E402
from pipeline.io.framework_file import load_framework  # noqa: E402
from pipeline.systems.polysystem import PolySystem  # noqa: E402

PYTHON = ROOT / ".venv" / "bin" / "python"
FLEXION = ROOT / ".venv" / "bin" / "flexion"
METHODS = ("local", "global", "global-m2")
CAS_TIMEOUT = 300.0
COMMAND_TIMEOUT = CAS_TIMEOUT + 120.0   # the command's own limit applies per CAS run
SINGULAR = ["Singular", "-q", "--no-warn", "-t"]
M2 = ["M2", "--script"]
SINGULAR_ERROR = "   ? "
LOCAL_TARGET_FILE = "double_watt_guided.toml"
LOCAL_TARGET_SECONDS = 0.5
MAX_RATIO = 2.0


# ---------------------------------------------------------------------------------------
# Runs and their medians

@dataclass(frozen=True)
class Run:
    """One timed run: ``seconds`` is None when it failed (``status`` says how)."""

    seconds: float | None
    status: str = "ok"          # "ok", "timeout" or "error"
    answer: str = ""            # a short result, to check that two runs did the same job
    message: str = ""

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def failure(status: str, message: str) -> Run:
    return Run(None, status, message=message)


def measure(job: Callable[[], Run], repeat: int) -> Run:
    """Median of ``repeat`` runs of ``job``; the first failure is returned as is."""
    runs: list[Run] = []
    for _ in range(repeat):
        run = job()
        if not run.ok:
            return run
        runs.append(run)
    seconds = statistics.median(r.seconds for r in runs if r.seconds is not None)
    return Run(seconds, answer=runs[-1].answer)


# ---------------------------------------------------------------------------------------
# Subprocesses

@dataclass(frozen=True)
class Finished:
    seconds: float
    returncode: int
    stdout: str
    stderr: str


def run_timed(argv: list[str], timeout: float, cwd: Path) -> Finished:
    """Run ``argv`` and time it from start to end of the process (wall clock).

    Raises ``subprocess.TimeoutExpired`` after killing the process group.
    """
    start = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=cwd, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.communicate()
        raise
    return Finished(time.perf_counter() - start, proc.returncode, out, err)


def run_command(argv: list[str], timeout: float) -> Run:
    """A command of ours (exit status 0 expected), wall time."""
    try:
        done = run_timed(argv, timeout, ROOT)
    except subprocess.TimeoutExpired:
        return failure("timeout", f"{' '.join(argv)}: no answer within {timeout:g} s")
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or done.stdout.strip().splitlines() or ["?"])[-1]
        return failure("error", f"{' '.join(argv)}: exit status {done.returncode}: {last}")
    return Run(done.seconds)


def answer_line(stdout: str) -> str | None:
    """The value of the last ``@@answer`` line of a script's output."""
    values = [ln.strip()[len("@@answer"):].strip() for ln in stdout.splitlines()
              if ln.strip().startswith("@@answer")]
    return values[-1] if values else None


def run_cas(argv: list[str], script: str, suffix: str, error_marker: str | None = None) -> Run:
    """A hand-written CAS script, timed from start to end of the CAS process.  The script
    prints its result as a line ``@@answer ...``; a run without it failed."""
    with tempfile.TemporaryDirectory(prefix="bench-order-") as tmp:
        path = Path(tmp) / f"raw{suffix}"
        path.write_text(script)
        try:
            done = run_timed(argv + [str(path)], CAS_TIMEOUT, Path(tmp))
        except subprocess.TimeoutExpired:
            return failure("timeout", f"{argv[0]}: no answer within {CAS_TIMEOUT:g} s")
        except FileNotFoundError:
            return failure("error", f"{argv[0]} is not installed")
    errors = [ln.strip() for ln in done.stdout.splitlines()
              if error_marker and ln.startswith(error_marker)]
    if errors:
        return failure("error", f"{argv[0]}: " + " | ".join(errors[:3]))
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no message"])[-1]
        return failure("error", f"{argv[0]}: exit status {done.returncode}: {last}")
    answer = answer_line(done.stdout)
    if answer is None:
        return failure("error", f"{argv[0]}: the script printed no answer")
    return Run(done.seconds, answer=answer)


# ---------------------------------------------------------------------------------------
# Measurements 1-3: the command, the interpreter, the model

def whole_command(path: Path, method: str) -> Run:
    return run_command([str(FLEXION), "order", str(path), "--method", method,
                        "--timeout", f"{CAS_TIMEOUT:g}"], COMMAND_TIMEOUT)


def start_up() -> Run:
    return run_command([str(PYTHON), "-c", "import pipeline.cli"], 60.0)


def build(path: Path) -> Run:
    start = time.perf_counter()
    framework_system(load_framework(path))
    return Run(time.perf_counter() - start)


# ---------------------------------------------------------------------------------------
# Measurement 4: the CAS run of the pipeline

def pipeline_cas(system: PolySystem, method: str) -> Run:
    """The back-end call of ``method``; its answer in the format of the raw scripts."""
    try:
        if method == "local":
            germ = singular.local_germ(system, CAS_TIMEOUT)
            vdim = germ.multiplicity if germ.dimension == 0 else -1
            return Run(germ.seconds, answer=f"vdim {vdim}")
        backend = singular if method == "global" else macaulay2
        ans = backend.global_multiplicity(system, CAS_TIMEOUT)
    except CasTimeout as e:
        return failure("timeout", str(e))
    except CasError as e:
        return failure("error", str(e))
    if method == "global":
        answer = f"components {ans.components}" if ans.route == "primdec" else ""
    elif not ans.isolated and ans.components == 0:
        answer = "not isolated"
    else:
        answer = f"components {ans.components}"
    return Run(ans.seconds, answer=answer)


# ---------------------------------------------------------------------------------------
# Measurement 5: hand-written scripts

def ideal(gens: list[str], zero: str = "0") -> str:
    return ", ".join(gens) if gens else zero


def global_ring(system: PolySystem) -> tuple[list[str], list[str], list[str]]:
    """Variables, generators of I and of mX in the ring of the global methods: over a
    number field, ``a`` is a variable and its minimal polynomial is in I and in mX."""
    q = system.over_q()
    return q.names, q.equations, q.maximal_ideal


def singular_global_header(system: PolySystem) -> str:
    names, gens, mx = global_ring(system)
    return (f"ring R = 0,({','.join(names)}),dp;\n"
            f"ideal I = {ideal(gens)};\n"
            f"ideal mX = {ideal(mx)};\n")


def raw_local_script(system: PolySystem) -> str:
    """Singular: X to the origin, local ordering ds, vdim of the standard basis."""
    names = ",".join(system.unknown_names())
    coeffs, minpoly = "0", ""
    if not system.field.is_rational:
        coeffs, minpoly = "(0,a)", f"minpoly = {system.minpoly_text()};\n"
    shift = ", ".join(f"{z} + ({x})" for z, x in zip(system.unknown_names(), system.point_texts()))
    return (f"ring R = {coeffs},({names}),dp;\n{minpoly}"
            f"ideal I = {ideal(system.equation_texts())};\n"
            f"map toOrigin = R, {shift};\n"
            "ideal I0 = toOrigin(I);\n"
            f"ring S = {coeffs},({names}),ds;\n{minpoly}"
            "ideal I0 = imap(R, I0);\n"
            'print("@@answer vdim " + string(vdim(std(I0))));\n'
            "quit;\n")


def raw_primdec_script(system: PolySystem) -> str:
    return ('LIB "primdec.lib";\n' + singular_global_header(system) +
            "list L = primdecGTZ(I);\n"
            'print("@@answer components " + string(size(L)));\n'
            "quit;\n")


def raw_sat_script(system: PolySystem) -> str:
    # Singular 4.3.1: sat returns list(saturation, exponent)
    return ('LIB "elim.lib";\n' + singular_global_header(system) +
            "ideal J = sat(I, mX)[1];\n"
            'print("@@answer saturation with " + string(size(J)) + " generators");\n'
            "quit;\n")


def raw_dimension_script(system: PolySystem) -> str:
    return singular_global_header(system) + 'print("@@answer " + string(dim(std(I))));\nquit;\n'


def raw_m2_script(system: PolySystem) -> str:
    names, gens, mx = global_ring(system)
    return (f"R = QQ[{','.join(names)}];\n"
            f"I = ideal({ideal(gens, '0_R')});\n"
            f"mX = ideal({ideal(mx)});\n"
            "J = saturate(I, mX);\n"
            'if isSubset(J, mX) then << "@@answer not isolated" << endl else (\n'
            "    C = primaryDecomposition saturate(I, J);\n"
            '    << "@@answer components " << #C << endl);\n')


def raw_local(system: PolySystem) -> Run:
    return run_cas(SINGULAR, raw_local_script(system), ".sing", SINGULAR_ERROR)


def raw_global(system: PolySystem, positive_dimensional: bool) -> Run:
    script = raw_sat_script(system) if positive_dimensional else raw_primdec_script(system)
    return run_cas(SINGULAR, script, ".sing", SINGULAR_ERROR)


def raw_global_m2(system: PolySystem) -> Run:
    return run_cas(M2, raw_m2_script(system), ".m2")


def ideal_dimension(system: PolySystem) -> int | None:
    """``dim(std(I))`` in the global ring (untimed); None if Singular could not say."""
    run = run_cas(SINGULAR, raw_dimension_script(system), ".sing", SINGULAR_ERROR)
    return int(run.answer) if run.ok else None


# ---------------------------------------------------------------------------------------
# One row per file and method

@dataclass
class Row:
    file: str
    method: str
    whole: Run
    startup: Run
    build: Run
    cas: Run
    raw: Run
    mark: str = ""              # "*" raw = sat(I, mX); "+" raw stopped after saturate
    radicals: bool = False      # the file has radicals: the command imports sympy
    notes: list[str] = field(default_factory=list)

    @property
    def ratio(self) -> float | None:
        if self.cas.ok and self.raw.ok and self.raw.seconds:
            return self.cas.seconds / self.raw.seconds
        return None


def raw_job(system: PolySystem, method: str) -> tuple[Callable[[], Run], str]:
    """The hand-written run of ``method`` and the mark of its cells (an ideal of unknown
    dimension is treated as positive-dimensional)."""
    if method == "local":
        return (lambda: raw_local(system)), ""
    if method == "global":
        dim = ideal_dimension(system)
        positive = dim is None or dim > 0
        return (lambda: raw_global(system, positive)), "*" if positive else ""
    return (lambda: raw_global_m2(system)), ""


def bench_row(path: Path, method: str, repeat: int) -> Row:
    fw = load_framework(path)
    system = framework_system(fw)
    raw, mark = raw_job(system, method)
    row = Row(path.name, method, radicals=bool(fw.radicals),
              whole=measure(lambda: whole_command(path, method), repeat),
              startup=measure(start_up, repeat),
              build=measure(lambda: build(path), repeat),
              cas=measure(lambda: pipeline_cas(system, method), repeat),
              raw=measure(raw, repeat), mark=mark)
    if method == "global-m2" and row.raw.answer == "not isolated":
        row.mark = "+"
    if row.cas.ok and row.raw.ok and row.cas.answer and row.raw.answer \
            and row.cas.answer != row.raw.answer:
        row.notes.append(f"answers differ: pipeline {row.cas.answer!r}, raw {row.raw.answer!r}")
    row.notes += [f"{what}: {run.message}" for what, run in
                  [("whole command", row.whole), ("start-up", row.startup),
                   ("CAS in pipeline", row.cas), ("raw CAS", row.raw)] if not run.ok]
    return row


# ---------------------------------------------------------------------------------------
# Output

HEADERS = ("file", "method", "whole command (s)", "start-up (s)", "build (s)",
           "CAS in pipeline (s)", "raw CAS (s)", "ratio pipeline-CAS/raw")


def cell(run: Run, mark: str = "") -> str:
    return f"{run.seconds:.3f}{mark}" if run.ok else run.status


def ratio_cell(row: Row) -> str:
    return "-" if row.ratio is None else f"{row.ratio:.2f}"


def table(rows: list[Row]) -> str:
    body = [(r.file, r.method, cell(r.whole), cell(r.startup), cell(r.build), cell(r.cas),
             cell(r.raw, r.mark), ratio_cell(r)) for r in rows]
    widths = [max(len(x) for x in col) for col in zip(HEADERS, *body)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(HEADERS, widths)),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(x.ljust(w) if i < 2 else x.rjust(w) for i, (x, w) in
                        enumerate(zip(line, widths))) for line in body]
    return "\n".join(lines)


def legend(rows: list[Row], repeat: int) -> str:
    lines = [f"median of {repeat} run(s); CAS time limit {CAS_TIMEOUT:g} s",
             "raw CAS: local = Singular vdim(std(I)) in ds at X moved to 0; "
             "global = Singular primdecGTZ(I); global-m2 = Macaulay2 saturate(I, mX), "
             "then primaryDecomposition saturate(I, J)"]
    if any(r.mark == "*" for r in rows):
        lines.append("* dim I > 0: raw CAS is the hand-written sat(I, mX) instead of "
                     "primdecGTZ(I) (which can take 8 minutes)")
    if any(r.mark == "+" for r in rows):
        lines.append("+ X is not isolated (saturate(I, mX) vanishes at X): the raw script "
                     "stops after saturate(I, mX), as the pipeline does")
    if radical := sorted({r.file for r in rows if r.radicals}):
        lines.append("build is timed in this process after a first, untimed build (imports "
                     f"warm); for {', '.join(radical)} the command also imports sympy "
                     "(about 0.3 s): in 'whole command', not in 'build'")
    lines += [f"! {r.file} {r.method}: {n}" for r in rows for n in r.notes]
    return "\n".join(lines)


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def targets(rows: list[Row]) -> str:
    lines = []
    for r in rows:
        if r.file == LOCAL_TARGET_FILE and r.method == "local":
            measured = f"{r.whole.seconds:.3f} s" if r.whole.ok else r.whole.status
            lines.append(f"target: flexion order --method local on {LOCAL_TARGET_FILE} < "
                         f"{LOCAL_TARGET_SECONDS:g} s: measured {measured} "
                         f"({verdict(r.whole.ok and r.whole.seconds < LOCAL_TARGET_SECONDS)})")
    for r in rows:
        if r.method not in ("local", "global"):
            continue
        if r.ratio is not None:
            measured, ok = f"{r.ratio:.2f}", r.ratio <= MAX_RATIO
        elif r.cas.ok and r.raw.status == "timeout":   # pipeline faster than the limit
            measured, ok = f"< {r.cas.seconds / CAS_TIMEOUT:.2f} (raw timeout)", True
        else:
            measured, ok = f"- (pipeline {r.cas.status}, raw {r.raw.status})", False
        what = " [raw = sat(I, mX)]" if r.mark == "*" else ""
        lines.append(f"target: CAS part within {MAX_RATIO:g}x of hand-written Singular "
                     f"({r.method}, {r.file}): ratio {measured}{what} ({verdict(ok)})")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------

def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("files", nargs="*", type=Path, metavar="FILE",
                   help="framework definition files (default: data/frameworks/*.toml)")
    p.add_argument("--methods", default=",".join(METHODS),
                   help="comma-separated, among local, global, global-m2 (default: all)")
    p.add_argument("--repeat", type=int, default=3, help="runs per measurement (default 3)")
    args = p.parse_args(argv)
    args.methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    if bad := [m for m in args.methods if m not in METHODS]:
        p.error(f"--methods: unknown {', '.join(bad)} (choose among {', '.join(METHODS)})")
    if args.repeat < 1:
        p.error("--repeat: must be at least 1")
    args.files = [f.resolve() for f in args.files] or sorted((ROOT / "data" / "frameworks").glob("*.toml"))
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    rows = []
    for path in args.files:
        for method in args.methods:
            print(f"... {path.name} {method}", file=sys.stderr, flush=True)
            rows.append(bench_row(path, method, args.repeat))
    print(table(rows))
    print()
    print(legend(rows, args.repeat))
    print()
    print(targets(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
