"""The ``flexion`` command line.

Exit status: 0 answered (and, for ``regress``, every file agrees with its published value);
1 the methods disagree, or a computed value differs from the published one (for ``rpr
hierarchy``: a real pose whose multiplicity is not level + 1, or two real-root counts differ); 2 bad input
(one message naming the file, the field and the problem); 3 no method could answer;
4 ``regress`` could not write its report (the table was printed), or ``batch`` could not
write a result to its store (a full disk: the rows before are kept); 70 an internal error (a
bug: one line with the exception and where it was raised, and a request to report it;
``FLEXION_DEBUG=1`` shows the traceback); 141 stdout was closed by its reader; 128 + N ended by
signal N (130 SIGINT, 143 SIGTERM), after stopping the CAS.  Every declared analysis
(:mod:`pipeline.analyses.registry`) exits with the status of its worst outcome over the files
(:data:`pipeline.analyses.protocol.EXIT_STATUS`: ok 0, disagree 1, undecided or failed 3);
for ``linkage``: 1 when two routes contradict each other; for ``infinitesimal``: 3 when second-order
rigidity is not decided for some file; for ``classical``: 3 when a file is not applicable
(approximate coordinates); for ``compare``: 1 and 3 as for ``order``; for ``shakiness``: 1
when the multiplicity of X differs from the one seed 001's theorem predicts, 3 when the levels
were not computed as asked (time-out, too many minors, CAS error); for ``batch``: 1 when a
row of the store is a disagreement, 3 when a row failed (bad input, CAS error, a lost
worker), 2 also for a store that already holds results without ``--resume``.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from pathlib import Path
from typing import Any, Callable

from pipeline import __version__
from pipeline.analyses.registry import DECLARED, declared
from pipeline.api import (
    bar_joint_manipulator,
    bar_joint_rigidity,
    checked_levels,
    checked_timeout,
    hierarchy_model,
    load,
)
from pipeline.errors import DefinitionError
from pipeline.frameworks.model import Framework
from pipeline.methods.registry import METHOD_CHOICES, methods_named


def _add_shakiness_and_draw(sub: Any) -> None:
    """The subcommands ``shakiness`` (declared) and ``draw``."""
    _add_analysis(sub, "shakiness")

    dr = sub.add_parser("draw", help="a picture of the framework at X (points, bars, pinned and "
                                     "derived points, guidance curves) with its infinitesimal "
                                     "flexes as arrows, or of the real poses of a 3-RPR "
                                     "design's first finite hierarchy level")
    dr.add_argument("file", metavar="FILE", help="framework or 3-RPR design file (TOML)")
    dr.add_argument("--levels", type=int, default=3, metavar="N",
                    help="3-RPR designs: look for the first finite level among V_1 .. V_N "
                         "(default 3)")
    dr.add_argument("--timeout", type=float, default=600.0, metavar="S",
                    help="3-RPR designs: wall-clock limit of the hierarchy in seconds "
                         "(default 600)")
    dr.add_argument("-o", "--output", default=None, metavar="OUT",
                    help="the picture: .svg, .png or .pdf (default: FILE's name with .svg)")
    dr.add_argument("--no-flexes", action="store_true", help="do not draw the flexes")
    dr.add_argument("--json", action="store_true", help="print what was drawn as JSON")


def _add_batch_and_report(sub: Any) -> None:
    """The subcommands ``report`` and ``batch``."""
    rp = sub.add_parser("report", help="one self-contained HTML page of a batch store: published "
                                       "versus computed, a summary with plots, every case with "
                                       "its drawing and each method's answer")
    rp.add_argument("store", metavar="STORE", help="the store: a results.sqlite or its folder")
    rp.add_argument("--html", default=None, metavar="FILE",
                    help="the page to write (default: report.html beside the store)")
    rp.add_argument("--json", action="store_true", help="print the page's summary as JSON")

    bt = sub.add_parser("batch", help="run a job file (definitions, sweeps, analyses) or every "
                                      "definition under a folder, in parallel on Dask, into an "
                                      "SQLite store that --resume continues")
    bt.add_argument("job", metavar="JOBFILE|DIR", help="job file (TOML) or folder of definitions")
    bt.add_argument("--workers", type=int, default=None, metavar="N",
                    help="local worker processes (default: one per core)")
    bt.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="a running Dask scheduler (tcp://host:8786) instead of local workers")
    bt.add_argument("--resume", action="store_true",
                    help="continue the store: compute only the (case, analysis) pairs missing")
    bt.add_argument("--out", default="flexion-results", metavar="DIR",
                    help="output folder; the store is DIR/results.sqlite (default flexion-results)")
    bt.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    bt.add_argument("--json", action="store_true", help="print the run's summary as JSON")
    bt.add_argument("--timeout", type=float, default=120.0, metavar="S",
                    help="time limit per case and analysis for a folder (a job file sets its "
                         "own 'timeout'; default 120)")


def _add_analysis(sub: Any, command: str) -> Any:
    """The subcommand of the analysis declared for ``command``
    (:mod:`pipeline.analyses.registry`): FILE arguments, one argument per declared option,
    and ``--json``.  A subcommand not asked for is not built (its module not imported)."""
    from pipeline.analyses.protocol import option_fields

    name = command.rsplit(" ", 1)[-1]
    if not sub.wants(name):
        return _Skipped()
    analysis = declared(command)
    p = sub.add_parser(name, help=analysis.help)
    p.add_argument("files", nargs="+", metavar="FILE", help=analysis.file_help)
    for f in option_fields(analysis.options):
        meta, name = f.metadata, f.name.replace("_", "-")
        if isinstance(f.default, bool):
            flag = meta["flag"] or (f"--no-{name}" if f.default else f"--{name}")
            p.add_argument(flag, dest=f.name, help=meta["help"],
                           action="store_false" if f.default else "store_true")
        else:
            p.add_argument(meta["flag"] or f"--{name}", dest=f.name, type=type(f.default),
                           default=f.default, metavar=meta["metavar"], help=meta["help"],
                           choices=list(meta["choices"]) if meta["choices"] else None)
    p.add_argument("--json", action="store_true", help="print one JSON object per file")
    return p


def _add_order(sub: Any) -> None:
    """The subcommand ``order``: the declared analysis, and ``--plot``."""
    _add_analysis(sub, "order").add_argument(
        "--plot", default=None, metavar="OUT",
        help="one FILE and a method set with numeric: draw the perturbation count's cluster "
             "radius against eps (log-log, fitted exponent) into OUT (.svg, .png or .pdf)")


def _add_rpr(sub: Any) -> None:
    """The subcommand ``rpr`` with ``hierarchy`` and ``bar-joint``."""
    rpr = sub.add_parser("rpr", help="3-RPR manipulators (bar-plate model)")
    if isinstance(rpr, _Skipped):
        return
    rsub = _Subcommands(rpr.add_subparsers(dest="rpr_command", required=True), None)
    _add_analysis(rsub, "rpr hierarchy")

    b = rsub.add_parser("bar-joint", help="the rigidity determinant of the bar-joint model "
                                          "against seed 001's factors s1 s2 s3, and for each "
                                          "FILE its region of V1, the bound n*, and its "
                                          "multiplicity in both models")
    b.add_argument("files", nargs="*", metavar="FILE", help="3-RPR manipulator file with a pose")
    b.add_argument("--methods", default="local,dual", metavar="M[,M...]",
                   help="flexion-order methods for both models (default local,dual)")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.add_argument("--timeout", type=float, default=120.0, metavar="S",
                   help="wall-clock limit per method and model in seconds (default 120)")


def _add_sg(sub: Any) -> None:
    """The subcommand ``sg`` (Stewart–Gough platforms): every analysis declared as
    ``sg NAME`` (:data:`pipeline.analyses.registry.DECLARED`) is ``flexion sg NAME``."""
    from pipeline.analyses.registry import DECLARED

    sg = sub.add_parser("sg", help="Stewart-Gough platforms (six legs, Study parameters)")
    if isinstance(sg, _Skipped):
        return
    group = _Subcommands(sg.add_subparsers(dest="sg_command", required=True), None)
    for command in DECLARED:
        if command.startswith("sg "):
            _add_analysis(group, command)


COMMANDS = ("order", "linkage", "infinitesimal", "shakiness", "draw", "report", "batch",
            "classical", "compare", "rpr", "sg", "regress")


class _Skipped:
    """Stands for the parser of a subcommand that was not asked for: every call is ignored
    and returns it again, so the builders below need not know."""

    def __getattr__(self, name: str) -> Callable[..., "_Skipped"]:
        return lambda *args, **kwargs: self


class _Subcommands:
    """``add_subparsers()`` of the top parser, building only the subcommand ``wanted`` (all
    when None: ``flexion -h`` lists them).  Building every subcommand's parser costs about 6 ms
    at every start of the command (issue 12, start-up)."""

    def __init__(self, subparsers: Any, wanted: str | None) -> None:
        self.subparsers, self.wanted = subparsers, wanted

    def wants(self, name: str) -> bool:
        """Is the subcommand ``name`` to be built?"""
        return self.wanted is None or name == self.wanted

    def add_parser(self, name: str, **kwargs: Any) -> Any:
        if self.wants(name):
            return self.subparsers.add_parser(name, **kwargs)
        return _Skipped()


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The command line's parser; with ``argv``, only the subcommand it names is built."""
    p = argparse.ArgumentParser(prog="flexion", description="Higher-order flexibility and "
                                "rigidity of frameworks: the exact flexion order of a configuration.")
    p.add_argument("--version", action="version", version=f"flexion {__version__}")
    wanted = argv[0] if argv and argv[0] in COMMANDS else None
    sub = _Subcommands(p.add_subparsers(dest="command", required=True), wanted)

    _add_order(sub)

    _add_analysis(sub, "linkage")
    _add_analysis(sub, "infinitesimal")
    _add_shakiness_and_draw(sub)
    _add_batch_and_report(sub)

    _add_analysis(sub, "classical")
    _add_analysis(sub, "compare")

    _add_rpr(sub)
    _add_sg(sub)

    r = sub.add_parser("regress", help="every file under DIR with published values: "
                                       "published versus computed flexion order, and for "
                                       "linkage and constraint files the published kinematic "
                                       "values")
    r.add_argument("root", nargs="?", default="data", metavar="DIR")
    r.add_argument("--method", choices=sorted(METHOD_CHOICES), default=None,
                   help="these methods on every file (default: per file the methods chosen "
                        "from the record of the last full run, DIR/regression_methods.json)")
    r.add_argument("--all-methods", action="store_true",
                   help="every method on every file (the full table; --method all)")
    r.add_argument("--json", action="store_true", help="print the report as JSON")
    r.add_argument("--timeout", type=float, default=300.0, metavar="S")
    r.add_argument("--report", default="reports/regression", metavar="PATH",
                   help="write PATH.txt and PATH.json, and keep the batch store in "
                        "PATH.sqlite (default reports/regression)")
    r.add_argument("--workers", type=int, default=None, metavar="N",
                   help="local worker processes (default: one per core)")
    r.add_argument("--resume", action="store_true",
                   help="continue the store PATH.sqlite: compute only what it lacks")
    r.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    return p


def _json_text(obj: Any, **options: Any) -> str:
    """``json.dumps(obj, **options)``; json is imported only when some output needs it."""
    import json

    return json.dumps(obj, **options)


def main(argv: list[str] | None = None) -> int:
    """Run one command.  SIGINT, SIGTERM and SIGHUP end it with one line on stderr and exit
    status 128 + the signal number; the running CAS (its whole process group) is killed and
    its temporary folder removed first (:func:`pipeline.backends.runner.run_script`)."""
    from pipeline.backends.runner import Interrupted, raise_interrupted

    previous = {s: signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        for s in previous:
            signal.signal(s, raise_interrupted)
    except ValueError:  # not the main thread: leave the handlers alone
        previous = {}
    try:
        return _command(argv)
    except BrokenPipeError:
        # the reader closed stdout (``flexion order F --json | head -1``): nothing is left to
        # say; stdout goes to /dev/null so that the interpreter's last flush is silent too
        _silence_stdout()
        return 128 + signal.SIGPIPE
    except KeyboardInterrupt:
        print("flexion: interrupted (SIGINT); the CAS processes were stopped", file=sys.stderr)
        return 128 + signal.SIGINT
    except Exception as e:  # noqa: BLE001 - a bug: one line and a status of its own
        if os.environ.get("FLEXION_DEBUG"):
            raise
        from pipeline.backends.runner import kill_running_cas

        kill_running_cas()
        where = _innermost_frame(e)
        said = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(e)[:300])
        print(f"flexion: internal error: {type(e).__name__}: {said}{where}; this is a "
              "bug in flexion, not a problem of the input: please report it with the command "
              "line and the definition file (FLEXION_DEBUG=1 shows the traceback)",
              file=sys.stderr)
        return INTERNAL_ERROR
    except Interrupted as e:
        print(f"flexion: stopped by {e}; the CAS processes were stopped", file=sys.stderr)
        return 128 + e.signum
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


#: the exit status of an internal error (a bug), as sysexits.h's EX_SOFTWARE
INTERNAL_ERROR = 70


def _innermost_frame(e: BaseException) -> str:
    """`` (at pipeline/x.py:N)`` for the innermost frame of the package in the traceback."""
    import traceback

    frames = [f for f in traceback.extract_tb(e.__traceback__) if "/pipeline/" in f.filename]
    if not frames:
        return ""
    f = frames[-1]
    return f" (at pipeline/{f.filename.rsplit('/pipeline/', 1)[1]}:{f.lineno})"


def _silence_stdout() -> None:
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _command(argv: list[str] | None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser(argv).parse_args(argv)
    try:
        if args.command != "report":  # no CAS, hence no --timeout
            checked_timeout(args.timeout)
        if args.command == "draw":
            checked_levels(args.levels)
        if args.command == "rpr" and args.rpr_command == "bar-joint":
            methods_named(args.methods.split(","))
        if args.command == "batch":
            from pipeline.batch.run import checked_scheduler, checked_workers

            if args.workers is not None:
                checked_workers(args.workers)
            if args.scheduler is not None:
                checked_scheduler(args.scheduler)
    except ValueError as e:
        print(f"flexion: --{e}", file=sys.stderr)
        return 2
    if args.command == "sg":
        return _run_analysis(declared(f"sg {args.sg_command}"), args)
    if args.command == "rpr":
        if args.rpr_command == "hierarchy":
            return _run_analysis(declared("rpr hierarchy"), args)
        return _bar_joint(args)
    if args.command in DECLARED and args.command != "order":  # order has --plot
        return _run_analysis(declared(args.command), args)
    if args.command == "batch":
        return _batch(args)
    if args.command == "draw":
        return _draw(args)
    if args.command == "report":
        return _report(args)
    if args.command == "order":
        methods = METHOD_CHOICES[args.method]
        if args.plot is not None:
            problem = _plot_problem(args.files, methods, args.plot)
            if problem:
                print(f"flexion: --plot: {problem}", file=sys.stderr)
                return 2
        return _run_analysis(declared("order"), args,
                             lambda res, _: _order_plot(res, _, args.plot))
    return _regress(args)


def _each_file(files: list[str], validate: Callable[[Any], Any],
               analyse: Callable[[Any, Any], Any]) -> list[Any] | None:
    """Every file is read and validated (``validate(model)``) before any is analysed, so no
    CAS runs unless all are valid; at the first bad one: one message on stderr and None.
    Then ``analyse(model, checked)`` for each, ``checked`` being what ``validate`` returned
    (the system or matrix it built, so that the analysis does not build it again)."""
    models = []
    for f in files:
        try:
            model = load(f)
            models.append((model, validate(model)))
        except DefinitionError as e:
            print(f"flexion: {e}", file=sys.stderr)
            return None
    results = []
    for m, checked in models:
        try:
            results.append(analyse(m, checked))
        except DefinitionError as e:  # a problem only the analysis finds
            print(f"flexion: {e}", file=sys.stderr)
            return None
    return results


def _plot_problem(files: list[str], methods: tuple[str, ...], plot: str) -> str:
    """Why ``--plot`` cannot be done, or ""."""
    from pipeline.reports.drawing import suffix_problem

    if len(files) != 1:
        return f"draws the evidence of one FILE, got {len(files)}"
    if "numeric" not in methods:
        return "draws the numeric method's evidence: choose --method numeric or all"
    return suffix_problem(plot)


def _run_analysis(analysis: Any, args: argparse.Namespace,
                  after: Callable[[list[Any], Any], int | None] | None = None) -> int:
    """Run a declared analysis on every FILE of ``args``: the options from the declared
    arguments (a bad value: exit status 2), every file read and prepared before any is
    computed (:func:`_each_file`: bad input is one message and exit status 2), then each
    computed and judged, and the results printed; ``after(results, options)`` may end with
    its own exit status.  The exit status is that of the worst outcome
    (:data:`pipeline.analyses.protocol.EXIT_STATUS`)."""
    from pipeline.analyses.protocol import EXIT_STATUS, option_fields, worst_outcome

    try:
        options = analysis.options(**{f.name: getattr(args, f.name)
                                      for f in option_fields(analysis.options)})
    except ValueError as e:
        print(f"flexion: --{e}", file=sys.stderr)
        return 2

    def prepare(model: Any) -> Any:
        analysis.accepts(model)
        return analysis.prepare(model, options)

    results = _each_file(args.files, prepare,
                         lambda _, case: analysis.judge(analysis.compute(case, options)))
    if results is None:
        return 2
    for res in results:
        print(_json_text(res.to_json()) if args.json else analysis.text(res))
    status = after(results, options) if after else None
    return status if status is not None else EXIT_STATUS[worst_outcome(
        [r.outcome for r in results])]


def _order_plot(results: list[Any], options: Any, plot: str | None) -> int | None:
    """``flexion order --plot OUT``: the numeric method's perturbation runs of the one FILE
    drawn into OUT; exit status 2 if OUT cannot be written."""
    if plot is None:
        return None
    from pipeline.reports.evidence_plot import perturbation_plot

    numeric = next(m for m in results[0].methods if m.method == "numeric")
    if numeric.perturbation is None:
        print(f"flexion: --plot: nothing drawn, the numeric method made no perturbed solve "
              f"({numeric.message or numeric.status})", file=sys.stderr)
        return None
    peeled, count = results[0].peel, numeric.multiplicity
    where = "" if peeled is None else " on the core of the Henneberg peel"
    if count is not None and peeled is not None:  # counted on the core
        count //= peeled["factor"]
    title = f"{results[0].name}: numeric method{where}, " + (
        "count not decided" if count is None else
        f"{count} solution{'' if count == 1 else 's'} near X"
        + ("" if peeled is None else f" (x {peeled['factor']} for the whole)"))
    try:
        perturbation_plot(numeric.perturbation, plot, title)
    except OSError as e:
        print(f"flexion: --plot: {plot} cannot be written ({e.strerror or e})", file=sys.stderr)
        return 2
    return None


def _draw(args: argparse.Namespace) -> int:
    from pipeline.reports.drawing import draw_framework, suffix_problem

    output = Path(args.output) if args.output else Path(Path(args.file).stem + ".svg")
    if suffix_problem(output):
        print(f"flexion: --output: {suffix_problem(output)}", file=sys.stderr)
        return 2

    from pipeline.manipulators.model import Manipulator
    from pipeline.platforms.model import StewartGough
    from pipeline.reports.rpr_drawing import draw_rpr_poses

    def validate(model: Any) -> Any:
        if isinstance(model, StewartGough):
            if model.study is None:
                raise DefinitionError(model.file, "quaternion", "missing: flexion draw shows "
                                      "the singularity surface through a pose")
            return None
        if isinstance(model, Manipulator):
            hierarchy_model(model)   # rational coordinates
            if model.parameters:
                raise DefinitionError(model.file, "parameters", "flexion draw needs numbers: "
                                      "a design with symbolic parameters has no real poses")
            return None
        if not isinstance(model, Framework):
            raise DefinitionError(model.file, "points", "flexion draw needs a framework file "
                                  "(points and bars), a 3-RPR design (base and platform) or "
                                  "a Stewart-Gough platform with a pose")
        return None

    def draw(model: Any, _: Any) -> Any:
        if isinstance(model, StewartGough):
            from pipeline.reports.platform_drawing import draw_platform_surface

            return draw_platform_surface(model, output)
        if isinstance(model, Manipulator):
            return draw_rpr_poses(model, output, args.levels, args.timeout)
        return draw_framework(model, output, not args.no_flexes)

    try:
        results = _each_file([args.file], validate, draw)
    except OSError as e:
        print(f"flexion: --output: {output} cannot be written ({e.strerror or e})",
              file=sys.stderr)
        return 2
    if results is None:
        return 2
    info = results[0]
    if args.json:
        print(_json_text(info.to_json()))
    elif info.subject == "platform":
        print(f"{info.output}: {info.note}")
    elif info.subject == "design":
        print(f"{info.output}: " + (f"the {info.poses} real poses of V_{info.level}"
                                    if info.level is not None else "the design only")
              + (f"; {info.note}" if info.note else ""))
    else:
        flexes = (f"; {info.flexes} nontrivial flexes, {info.flexes_drawn} drawn"
                  if not args.no_flexes else "")
        print(f"{info.output}: {len(info.points)} points, {info.bars} bars{flexes}"
              + (f"; guidance not drawn: {', '.join(info.guidance_not_drawn)}"
                 if info.guidance_not_drawn else ""))
    return 3 if info.cas_failed else 0


def _report(args: argparse.Namespace) -> int:
    import sqlite3

    from pipeline.batch.store import StoreError
    from pipeline.reports.html_report import OutputIsNotAPage, write_report

    store = Path(args.store)
    if store.is_dir():
        store = store / "results.sqlite"
    if not store.is_file():
        print(f"flexion: {store}: no store there (flexion batch --out writes one)",
              file=sys.stderr)
        return 2
    output = Path(args.html) if args.html else store.with_name("report.html")
    try:
        summary = write_report(store, output)
    except OutputIsNotAPage as e:
        print(f"flexion: --html: {e}", file=sys.stderr)
        return 2
    except StoreError as e:
        print(f"flexion: {store}: {e}", file=sys.stderr)
        return 2
    except sqlite3.Error as e:
        print(f"flexion: {store}: not a results store ({e})", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"flexion: --html: {output} cannot be written ({e.strerror or e})", file=sys.stderr)
        return 2
    if args.json:
        print(_json_text(summary))
    else:
        print(f"{output}: {summary['rows']} rows, {summary['agree']} of {summary['published']} "
              f"agree with their published values, {summary['drawings']} drawings")
    return 0 if summary["agree"] == summary["published"] else 1


def _batch(args: argparse.Namespace) -> int:
    import sqlite3

    from pipeline.batch.jobfile import directory_job, read_job
    from pipeline.batch.progress import BatchProgress, progress_mode
    from pipeline.batch.run import run_batch
    from pipeline.batch.store import ResultStore, StoreError

    try:
        job = (directory_job(args.job, args.timeout) if Path(args.job).is_dir()
               else read_job(args.job))
    except DefinitionError as e:
        print(f"flexion: {e}", file=sys.stderr)
        return 2
    path = Path(args.out) / "results.sqlite"
    try:
        store = ResultStore(path)
        held = store.count()
    except StoreError as e:
        print(f"flexion: --out: {path} {e}", file=sys.stderr)
        return 2
    except (OSError, sqlite3.Error) as e:
        print(f"flexion: --out: {path} cannot be used as the store ({e})", file=sys.stderr)
        return 2
    with store:
        if held and not args.resume:
            print(f"flexion: {path}: holds {held} results already; --resume continues it, or "
                  "choose another --out", file=sys.stderr)
            return 2
        try:
            summary = run_batch(job, store, args.workers, args.scheduler, args.resume,
                                BatchProgress(progress_mode(args.quiet)))
        except sqlite3.Error as e:   # a full disk, the store's folder gone
            print(f"flexion: {path}: a result could not be written ({e}); the rows finished "
                  "before are kept: make room and continue with --resume", file=sys.stderr)
            return 4
        except (OSError, TimeoutError) as e:  # a scheduler that cannot be reached
            if not args.scheduler:
                raise
            print(f"flexion: --scheduler: {args.scheduler}: no cluster to run on ({e})",
                  file=sys.stderr)
            return 2
        statuses = store.statuses({(c.case_id, a.key) for c, a in job.all_pairs()})
    if args.json:
        print(_json_text(summary.to_json()))
    else:
        print(f"{summary.job}: {summary.done} computed, {summary.skipped} already in the store, "
              f"{summary.failed} failed; statuses {summary.by_status}; {summary.seconds:.1f} s; "
              f"store {summary.store}")
    if "disagree" in statuses:
        return 1
    return 3 if statuses & {"bad-input", "cas-error", "error"} else 0


def _bar_joint(args: argparse.Namespace) -> int:
    from pipeline.texts.bar_joint_text import bar_joint_text

    models = _each_file(args.files, bar_joint_manipulator, lambda m, _: m)
    if models is None:
        return 2
    res = bar_joint_rigidity(models, args.methods.split(","), args.timeout)
    print(_json_text(res.to_json()) if args.json else bar_joint_text(res))
    if res.disagreements:
        return 1
    answered = res.determinant.status == "ok" and all(
        m.answered for c in res.configurations for r in (c.bar_plate, c.bar_joint)
        for m in r.methods)
    return 0 if answered else 3


def _regression_store(report: str, resume: bool) -> Path:
    """The batch store of ``flexion regress``: PATH.sqlite beside the report, emptied first
    unless ``resume``; with no report (``--report ""``), or where its folder cannot be
    written, a temporary one (the tables are still printed; the report's own write then
    fails with exit status 4)."""
    import tempfile

    store = Path(report + ".sqlite")
    try:
        if not report:
            raise OSError("no report")
        store.parent.mkdir(parents=True, exist_ok=True)
        if not resume:
            for old in (store, Path(f"{store}-wal"), Path(f"{store}-shm")):
                old.unlink(missing_ok=True)
        if os.access(store.parent, os.W_OK):
            return store
    except OSError:
        pass
    return Path(tempfile.mkdtemp(prefix="flexion-regress-")) / "results.sqlite"


def _regress(args: argparse.Namespace) -> int:
    """The main job: the flexion-order rows as a batch on Dask (the methods per file from the
    record of the last full run, or ``--method``/``--all-methods``), then the kinematic and the
    hierarchy rows, and the Stewart–Gough rows; the tables printed, PATH.txt and PATH.json
    written."""
    root = args.root
    if not Path(root).is_dir():
        print(f"flexion: {root}: not a folder", file=sys.stderr)
        return 2
    if args.workers is not None:
        from pipeline.batch.run import checked_workers

        try:
            checked_workers(args.workers)
        except ValueError as e:
            print(f"flexion: --{e}", file=sys.stderr)
            return 2
    from pipeline.batch.progress import progress_mode
    from pipeline.methods.registry import METHODS
    from pipeline.reports.hierarchy_regression import (
        hierarchy_regression_text,
        run_hierarchy_regression,
    )
    from pipeline.reports.kinematic_regression import (
        kinematic_regression_text,
        run_kinematic_regression,
    )
    from pipeline.reports.platform_regression import (
        platform_regression_text,
        run_platform_regression,
    )
    from pipeline.reports.regression import (
        REGRESS_SCHEMA,
        progress_to_stderr,
        regression_text,
        run_regression_batch,
    )

    chosen = "all" if args.all_methods else args.method
    methods = METHOD_CHOICES[chosen] if chosen else None
    store = _regression_store(args.report, args.resume)
    from pipeline.batch.store import StoreError

    try:
        rows, summary = run_regression_batch(root, methods, args.timeout, store, args.resume,
                                             args.workers, progress_mode(args.quiet))
    except (StoreError, OSError) as e:
        print(f"flexion: --report: the store {store} cannot be used ({e})", file=sys.stderr)
        return 4
    say = (lambda msg: None) if args.quiet else progress_to_stderr
    kin = run_kinematic_regression(root, args.timeout, say)
    hier = run_hierarchy_regression(root, args.timeout, say)
    plat = run_platform_regression(root, args.timeout, say)
    shown = methods or METHODS
    text = regression_text(rows, shown)
    if kin:
        text += "\n\n" + kinematic_regression_text(kin)
    if hier:
        text += "\n\n" + hierarchy_regression_text(hier)
    if plat:
        text += "\n\n" + platform_regression_text(plat)
    data = {"schema": REGRESS_SCHEMA, "root": root, "methods": list(shown),
            "timeout": args.timeout, "plan": "asked" if methods else "record",
            "batch": summary.to_json(),
            "rows": [r.to_json() for r in rows],
            "kinematic_rows": [r.to_json() for r in kin],
            "hierarchy_rows": [r.to_json() for r in hier],
            "platform_rows": [r.to_json() for r in plat],
            "all_ok": all(r.status == "ok" for r in rows) and not any(r.failed for r in kin)
            and not any(r.failed for r in hier) and not any(r.failed for r in plat)}
    print(_json_text(data, indent=2) if args.json else text)
    if args.report and not _write_report(args.report, text, data):
        return 4
    return 0 if data["all_ok"] else 1


def _write_report(report: str, text: str, data: dict[str, Any]) -> bool:
    """``REPORT.txt`` and ``REPORT.json`` of the main job, each written atomically; False (and
    one line on stderr) if they cannot be written."""
    from pipeline.io.values import write_atomically

    try:
        Path(report).parent.mkdir(parents=True, exist_ok=True)
        write_atomically(Path(report + ".txt"), text + "\n")
        write_atomically(Path(report + ".json"), _json_text(data, indent=2) + "\n")
    except OSError as e:
        print(f"flexion: --report: cannot write {report}.txt and {report}.json "
              f"({e.strerror or e}); the table above is complete", file=sys.stderr)
        return False
    return True


if __name__ == "__main__":
    sys.exit(main())
