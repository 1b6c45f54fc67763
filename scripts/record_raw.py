#!/usr/bin/env python3
"""Record the raw output of the ``order`` and ``rpr hierarchy`` analyses on the reference
files, for the tests of their judging (``tests/recordings/ANALYSIS/``;
``docs/architecture.md``, "Recorded raw output").

order: every file under data/ with a published ``[expect]`` (bar-plate or framework) or
``[expect_bar_joint]`` value; hierarchy: every file with ``[expect_hierarchy]``, one level
past the deepest published one, its real poses checked by dual and numeric; linkage: every
linkage and constraint-equation file with ``[expect]``, with the main job's options (the raw
output is the definition and the transcript of Singular's answers,
:mod:`pipeline.analyses.replayed`).  Each is prepared
and computed with the real back-ends, and the raw output is written with what produced it:
this package's version, the back-end versions, the date, the options.  The recordings are
data, not expected values: the tests judge them and compare with the published values in the
data files.

    .venv/bin/python scripts/record_raw.py [--analysis order|hierarchy|linkage|classical]
                                           [--methods local,global,modular,dual] [--timeout 20]

``tests/analyses/test_recordings_live.py`` (slow) checks that today's back-ends still give
the recorded answers.
"""

from __future__ import annotations

import argparse
import datetime
import json
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline import __version__  # noqa: E402
from pipeline.analyses.models import load  # noqa: E402
from pipeline.analyses.hierarchy import HIERARCHY, HierarchyOptions  # noqa: E402
from pipeline.analyses.order import ORDER, OrderOptions  # noqa: E402
from pipeline.io.values import read_toml  # noqa: E402

RECORDINGS = REPO / "tests" / "recordings"
DEFAULT_METHODS = "local,global,modular,dual"
HIERARCHY_TIMEOUT = 600.0


def hierarchy_cases(root: Path) -> list[tuple[Path, int]]:
    """(file, levels) for every published hierarchy under ``root``: one level past the
    deepest published one, so that its poses are judged (the regression's choice)."""
    from pipeline.reports.hierarchy_regression import hierarchy_levels_needed

    cases = []
    for path in sorted(root.rglob("*.toml")):
        data = read_toml(str(path))
        if "expect_hierarchy" in data:
            cases.append((path, hierarchy_levels_needed(data["expect_hierarchy"])))
    return cases


def record_hierarchy(path: Path, levels: int) -> dict:
    options = HierarchyOptions(levels=levels, timeout=HIERARCHY_TIMEOUT)
    raw = HIERARCHY.compute(HIERARCHY.prepare(load(path), options), options)
    from pipeline.backends.singular_rpr import parse_hierarchy_output

    backends = sorted({m["backend"] for c in raw["checks"] if c["engine"]
                       for m in c["engine"]["methods"] if m["backend"]}
                      | ({raw["recount"]["version"]} if raw["recount"] else set())
                      | ({parse_hierarchy_output(raw["hierarchy"]).version}
                         if raw["hierarchy"] else set()))
    return {"recorded_by": {"flexion": __version__, "backends": backends,
                            "date": datetime.date.today().isoformat(),
                            "command": "scripts/record_raw.py --analysis hierarchy"},
            "file": str(path.relative_to(REPO)),
            "options": {"levels": levels, "methods": list(options.methods),
                        "timeout": HIERARCHY_TIMEOUT}, "raw": raw}


LINKAGE_TIMEOUT = 300.0
CLASSICAL_TIMEOUT = 600.0
#: for a published "inf": flexible at every order up to here (7 costs 2 minutes)
CLASSICAL_INF_SEARCH = 6


def classical_options(path: Path):
    """The options the published sequence of ``path`` needs: one order past its largest
    finite N(k) (at least :data:`CLASSICAL_INF_SEARCH`), k up to its largest published k."""
    from pipeline.analyses.classical import ClassicalOptions

    expect = load(path).expect_classical
    finite = [n for _, n in expect.sequence if n != "inf"]
    return ClassicalOptions(max_order=max(finite + [CLASSICAL_INF_SEARCH - 1]) + 1,
                            max_k=max(k for k, _ in expect.sequence),
                            timeout=CLASSICAL_TIMEOUT)


def _singular_version() -> str:
    """The installed Singular's version line (its answers do not carry one)."""
    import subprocess

    out = subprocess.run(["Singular", "-q", "-c", "print(system(\"version\")); quit;"],
                         capture_output=True, text=True, timeout=60)
    return f"Singular {out.stdout.strip()}"


def _record_classical(only: set[Path]) -> int:
    from pipeline.analyses.classical import CLASSICAL

    out = RECORDINGS / "classical"
    out.mkdir(parents=True, exist_ok=True)
    for path in sorted((REPO / "data").rglob("*.toml")):
        if "expect_classical" not in read_toml(str(path)) or (only and path.resolve() not in only):
            continue
        options = classical_options(path)
        raw = CLASSICAL.compute(CLASSICAL.prepare(load(path), options), options)
        raw["file"] = str(path.relative_to(REPO))
        rec = {"recorded_by": {"flexion": __version__, "backends": [_singular_version()],
                               "date": datetime.date.today().isoformat(),
                               "command": "scripts/record_raw.py --analysis classical"},
               "file": raw["file"], "raw": raw}
        target = out / recording_name(path, "classical")
        target.write_text(json.dumps(rec, indent=1, sort_keys=True) + "\n")
        calls = [c for c in raw["calls"] if c["call"] != "clock"]
        print(f"{target.relative_to(REPO)}: {len(calls)} Singular calls", flush=True)
    return 0


def record_linkage(path: Path) -> dict:
    """The raw output of ``flexion linkage`` on ``path`` with the main job's options."""
    from pipeline.analyses.linkage import LINKAGE, LinkageOptions
    from pipeline.reports.kinematic_regression import regression_order

    model = load(path)
    options = LinkageOptions(order=regression_order(model), timeout=LINKAGE_TIMEOUT)
    raw = LINKAGE.compute(LINKAGE.prepare(model, options), options)
    raw["file"] = str(path.relative_to(REPO))
    backend = LINKAGE.judge(raw).backend
    return {"recorded_by": {"flexion": __version__, "backends": [backend] if backend else [],
                            "date": datetime.date.today().isoformat(),
                            "command": "scripts/record_raw.py --analysis linkage"},
            "file": raw["file"], "raw": raw}


def _record_linkages(only: set[Path]) -> int:
    from pipeline.reports.kinematic_regression import kinematic_reference_files

    out = RECORDINGS / "linkage"
    out.mkdir(parents=True, exist_ok=True)
    for path in kinematic_reference_files(REPO / "data"):
        if only and path.resolve() not in only:
            continue
        rec = record_linkage(path)
        target = out / recording_name(path, "linkage")
        target.write_text(json.dumps(rec, indent=1, sort_keys=True) + "\n")
        calls = [c for c in rec["raw"]["calls"] if c["call"] != "clock"]
        print(f"{target.relative_to(REPO)}: {len(calls)} Singular calls", flush=True)
    return 0


def reference_cases(root: Path) -> list[tuple[Path, str]]:
    """(file, model) for every published flexion order under ``root``."""
    cases = []
    for path in sorted(root.rglob("*.toml")):
        data = read_toml(str(path))
        if "expect" in data and ("points" in data or "base" in data):
            cases.append((path, "bar-plate"))
        if "expect_bar_joint" in data:
            cases.append((path, "bar-joint"))
    return cases


def recording_name(path: Path, model: str) -> str:
    """The recording's file name: the data file's path below data/, and the model."""
    stem = "__".join(path.relative_to(REPO / "data").with_suffix("").parts)
    return f"{stem}.{model}.json"


def record(path: Path, model: str, methods: tuple[str, ...], timeout: float) -> dict:
    options = OrderOptions(timeout=timeout, model=model, methods=methods)
    raw = ORDER.compute(ORDER.prepare(load(path), options), options)
    backends = sorted({m["backend"] for m in raw["methods"] if m["backend"]})
    return {"recorded_by": {"flexion": __version__, "backends": backends,
                            "date": datetime.date.today().isoformat(),
                            "command": f"scripts/record_raw.py --methods {','.join(methods)} "
                                       f"--timeout {timeout:g}"},
            "file": str(path.relative_to(REPO)), "model": model,
            "options": {"methods": list(methods), "timeout": timeout}, "raw": raw}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--analysis", choices=("order", "hierarchy", "linkage", "classical"),
                   default="order")
    p.add_argument("--methods", default=DEFAULT_METHODS)
    p.add_argument("--timeout", type=float, default=20.0)
    p.add_argument("files", nargs="*", help="only these data files (default: all)")
    args = p.parse_args()
    methods = tuple(args.methods.split(","))
    only = {Path(f).resolve() for f in args.files}
    if args.analysis == "hierarchy":
        return _record_hierarchies(only)
    if args.analysis == "linkage":
        return _record_linkages(only)
    if args.analysis == "classical":
        return _record_classical(only)
    out = RECORDINGS / "order"
    out.mkdir(parents=True, exist_ok=True)
    for path, model in reference_cases(REPO / "data"):
        if only and path.resolve() not in only:
            continue
        rec = record(path, model, methods, args.timeout)
        target = out / recording_name(path, model)
        # relative paths: the recording does not depend on where the checkout is
        rec["raw"]["context"]["file"] = rec["file"]
        target.write_text(json.dumps(rec, indent=1, sort_keys=True) + "\n")
        answers = {m["method"]: (m["status"], m["multiplicity"], m["infinite"])
                   for m in rec["raw"]["methods"]}
        print(f"{target.relative_to(REPO)}: {answers}", flush=True)
    return 0


def _record_hierarchies(only: set[Path]) -> int:
    out = RECORDINGS / "hierarchy"
    out.mkdir(parents=True, exist_ok=True)
    for path, levels in hierarchy_cases(REPO / "data"):
        if only and path.resolve() not in only:
            continue
        rec = record_hierarchy(path, levels)
        rec["raw"]["context"]["file"] = rec["file"]
        target = out / recording_name(path, "bar-plate")
        target.write_text(json.dumps(rec, indent=1, sort_keys=True) + "\n")
        print(f"{target.relative_to(REPO)}: {len(rec['raw']['checks'])} poses checked, "
              f"error {rec['raw']['error']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
