"""Job files of ``flexion batch``: which definitions (paths, globs, sweeps of perturbed
copies of a template) and which analyses, with their time limit.

A job file (TOML)::

    name = "perturbed flat triangles"
    timeout = 60                           # seconds: the limit of each method (each CAS run)
    deadline = 600                         # seconds a case may run in all (default below)

    [[analyses]]
    kind = "order"                         # order | infinitesimal | shakiness | linkage |
                                           # hierarchy | sg-solve | sg-singularity
    methods = ["local", "dual"]            # for kind = "order" (default ["local"])

    [[analyses]]
    kind = "hierarchy"                     # 3-RPR designs: flexion rpr hierarchy
    levels = 3                             # V_1 .. V_levels (default 3)
    check = false                          # check each real pose by the order methods

    [[analyses]]
    kind = "sg-solve"                      # Stewart-Gough designs: flexion sg solve
    check = false                          # cross-check by phcpy (default true)

    [inputs]
    files = ["../data/frameworks/*.toml"]  # paths and globs, relative to the job file; a
                                           # path that names a file is taken literally

    [[sweeps]]
    template = "../data/frameworks/flat_triangle.toml"
    copies = 500
    seed = 1
    perturb = "1/100"                      # each coordinate moves by at most this
    denominator = 100000                   # offsets k/denominator (default 1000 * den(perturb))
    points = ["B"]                         # which points move (default: every free point;
                                           # of a 3-RPR template M1..M3, m1..m3, of a
                                           # Stewart-Gough template B1..B6, P1..P6; default all)

A sweep's copy k (case ``template#i.k`` for sweep i) adds to each moved coordinate an
independent random rational k/denominator in [-perturb, perturb], drawn from
``random.Random`` seeded with (seed, k): the same job gives the same cases on every machine.
A bar's length is read from the configuration, so each copy is a new configuration of the
same graph; a copy that violates the template's guidance equations is recorded as bad input,
and the batch goes on.  A copy of a 3-RPR design keeps the template's pose (its leg lengths
follow from it), and so does a copy of a Stewart–Gough design with a pose; a copy of a
Stewart–Gough design given by its leg lengths keeps the lengths (a new design with the same
legs: the sweep of designs near Dietmaier's).  A copy drops the template's published values
(``[expect*]``).
``flexion batch DIR`` is the job "every ``*.toml`` under DIR, kind order, method local".
"""

from __future__ import annotations

import copy
import glob
import hashlib
import json
import os
import random
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from pipeline.errors import DefinitionError
from pipeline.io.values import read_toml

KINDS = ("order", "infinitesimal", "shakiness", "linkage", "hierarchy", "sg-solve",
         "sg-singularity")
TOP_KEYS = {"name", "timeout", "deadline", "analyses", "inputs", "sweeps", "description"}
MAX_COPIES = 1_000_000
HIERARCHY_LEVELS = 3   # V_1 .. V_3: the 32 points of a generic design
DEFAULT_TIMEOUT = 120.0


@dataclass(frozen=True)
class Analysis:
    """One analysis of every case: ``kind``; for ``order`` its methods, for ``hierarchy``
    the number of levels and whether each real pose is checked by the flexion-order
    methods (``flexion rpr hierarchy --levels N [--no-check]``)."""

    kind: str
    methods: tuple[str, ...] = ()
    levels: int = 0
    check: bool = False
    #: for ``order`` of a 3-RPR file: the model (``bar-joint``; "" is the bar-plate model)
    model: str = ""
    #: this analysis's time limit when it is not the job's (the regression's per-file limits)
    limit: float | None = None

    @property
    def key(self) -> str:
        """The analysis column of the store: ``order[local,dual]``, ``infinitesimal``,
        ``hierarchy[levels=3]``, ``hierarchy[levels=4,check]``, ``order[local;bar-joint]``,
        ``order[dual;limit=60]``, ``sg-solve[check]``."""
        if self.kind == "hierarchy":
            parts = [f"levels={self.levels}" + (",check" if self.check else "")]
        elif self.kind == "sg-solve":
            parts = ["check"] if self.check else []
        else:
            parts = [",".join(self.methods)] if self.methods else []
        if self.model:
            parts.append(self.model)
        if self.limit is not None:
            parts.append(f"limit={self.limit:g}")
        return f"{self.kind}[{';'.join(parts)}]" if parts else self.kind

    def timeout_in(self, job_timeout: float) -> float:
        """The time limit of this analysis in a job whose limit is ``job_timeout``."""
        return self.limit if self.limit is not None else job_timeout

    def default_deadline(self, timeout: float) -> float:
        """How long one case of this analysis may run in all before the batch stops it (its
        worker is restarted): three times the sum of its time limits plus two minutes.  The
        limits: ``timeout`` for each method of ``order`` (the methods run one after the
        other); for ``shakiness`` the Singular run and the engine's checks each get
        ``timeout``; for ``hierarchy`` with ``check`` the levels and each of the two check
        methods; ``timeout`` once for the others.  Python's own work (reading, building the
        systems, minors) is outside every limit: hence the margin.  A case past the deadline
        is stuck (a loop in Python, a limit not honoured)."""
        limits = (len(self.methods) if self.kind == "order" else
                  2 if self.kind == "shakiness" else
                  3 if self.kind == "hierarchy" and self.check else 1)
        return 3 * self.timeout_in(timeout) * max(1, limits) + 120


@dataclass(frozen=True)
class Case:
    """One definition to analyse: ``data`` is what its TOML file parses to (a sweep's copy
    already perturbed), ``case_id`` names it in the store (``path`` or ``path#k``)."""

    case_id: str
    data: dict[str, Any]

    def input_hash(self, analysis: Analysis, timeout: float) -> str:
        """SHA-256 of the case data, the analysis, the time limit and the tool's version: a
        row of the store is reused by ``--resume`` only for the same question asked of the
        same code."""
        from pipeline import __version__

        text = json.dumps([self.data, analysis.key, timeout, __version__], sort_keys=True,
                          default=str)
        return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class Job:
    """A parsed job: its name, the cases, the analyses and the time limit per analysis."""

    file: str
    name: str
    cases: tuple[Case, ...]
    analyses: tuple[Analysis, ...]
    timeout: float
    deadline: float | None = None
    #: the (case, analysis) pairs to compute when not every case gets every analysis (the
    #: regression chooses the methods per file); empty: all of ``cases`` x ``analyses``
    pairs: tuple[tuple[Case, Analysis], ...] = ()

    def all_pairs(self) -> list[tuple[Case, Analysis]]:
        """The (case, analysis) pairs of the job."""
        return list(self.pairs) or [(c, a) for c in self.cases for a in self.analyses]

    def deadline_of(self, analysis: Analysis) -> float:
        """The job file's ``deadline``, else :meth:`Analysis.default_deadline`."""
        return self.deadline if self.deadline is not None else \
            analysis.default_deadline(self.timeout)


def _fail(file: str, field: str, problem: str) -> DefinitionError:
    return DefinitionError(file, field, problem)


def _analyses(file: str, raw: Any) -> tuple[Analysis, ...]:
    from pipeline.methods.registry import METHODS

    if raw is None:
        return (Analysis("order", ("local",)),)
    if not isinstance(raw, list) or not raw:
        raise _fail(file, "analyses", "must be a non-empty list of tables [[analyses]]")
    out = []
    for i, a in enumerate(raw):
        where = f"analyses[{i}]"
        if not isinstance(a, dict) or a.get("kind") not in KINDS:
            raise _fail(file, f"{where}.kind", f"must be one of {', '.join(KINDS)}")
        unknown = set(a) - {"kind", "methods", "levels", "check"}
        if unknown:
            raise _fail(file, where, f"unknown key {sorted(unknown)[0]!r}")
        if a["kind"] != "hierarchy" and "levels" in a:
            raise _fail(file, where, "only kind 'hierarchy' takes levels")
        if a["kind"] not in ("hierarchy", "sg-solve") and "check" in a:
            raise _fail(file, where, "only kinds 'hierarchy' and 'sg-solve' take check")
        methods: tuple[str, ...] = ()
        if a["kind"] == "order":
            m = a.get("methods", ["local"])
            if not isinstance(m, list) or not m or any(x not in METHODS for x in m):
                raise _fail(file, f"{where}.methods",
                            f"must be a non-empty list of methods from {', '.join(METHODS)}")
            methods = tuple(m)
        elif "methods" in a:
            raise _fail(file, f"{where}.methods", "only kind 'order' takes methods")
        if a["kind"] == "hierarchy":
            from pipeline.api import MAX_LEVELS

            levels, check = a.get("levels", HIERARCHY_LEVELS), a.get("check", False)
            if isinstance(levels, bool) or not isinstance(levels, int) or \
                    not 1 <= levels <= MAX_LEVELS:
                raise _fail(file, f"{where}.levels", f"must be an integer from 1 to {MAX_LEVELS}")
            if not isinstance(check, bool):
                raise _fail(file, f"{where}.check", "must be true or false")
            out.append(Analysis("hierarchy", (), levels, check))
            continue
        if a["kind"] == "sg-solve":
            check = a.get("check", True)
            if not isinstance(check, bool):
                raise _fail(file, f"{where}.check", "must be true or false")
            out.append(Analysis("sg-solve", (), 0, check))
            continue
        out.append(Analysis(a["kind"], methods))
    return tuple(out)


def _case_id(path: str, base: Path) -> str:
    """A definition's name in the store: its path relative to the job file's folder (as the
    job names it, so that a moved checkout resumes the same store), normalised."""
    return os.path.normpath(os.path.relpath(path, base))


def _files(file: str, base: Path, raw: Any) -> list[Case]:
    if raw is None:
        return []
    if not isinstance(raw, dict) or set(raw) - {"files"}:
        raise _fail(file, "inputs", "must be a table with the key 'files'")
    patterns = raw.get("files", [])
    if not isinstance(patterns, list) or not all(isinstance(p, str) for p in patterns):
        raise _fail(file, "inputs.files", "must be a list of paths or globs (strings)")
    cases = []
    for i, pattern in enumerate(patterns):
        if not pattern.strip():
            raise _fail(file, f"inputs.files[{i}]", "is empty: give a path or a glob")
        full = pattern if Path(pattern).is_absolute() else str(base / pattern)
        if os.path.isdir(full):
            raise _fail(file, f"inputs.files[{i}]", f"{pattern!r} is a folder: give its files "
                                                    "or a glob such as 'folder/*.toml'")
        # a path that names a file is that file, even with glob characters ("[a].toml")
        found = [full] if os.path.lexists(full) else sorted(glob.glob(full, recursive=True))
        if not found:
            raise _fail(file, f"inputs.files[{i}]", f"{pattern!r} matches no file")
        cases += [Case(_case_id(p, base), read_toml(p)) for p in found]
    return cases


def _fraction(file: str, where: str, value: Any) -> Fraction:
    try:
        f = Fraction(str(value)) if isinstance(value, (int, str)) else None
    except (ValueError, ZeroDivisionError):
        f = None
    if f is None or f < 0:
        raise _fail(file, where, "must be a non-negative exact number such as \"1/100\"")
    return f


MANIPULATOR_POINTS = {"M1": ("base", 0), "M2": ("base", 1), "M3": ("base", 2),
                      "m1": ("platform", 0), "m2": ("platform", 1), "m3": ("platform", 2)}
PLATFORM_POINTS = {**{f"B{i + 1}": ("base", i) for i in range(6)},
                   **{f"P{i + 1}": ("platform", i) for i in range(6)}}
#: a design's pose (3-RPR: pose, rotation, position; Stewart–Gough: quaternion,
#: translation, study): a copy's leg lengths follow from it
TEMPLATE_POSE_KEYS = ("pose", "rotation", "position", "quaternion", "translation", "study")


def _movable_points(file: str, where: str, template: str, path: str,
                    data: dict[str, Any]) -> tuple[dict[str, tuple[str, Any]], list[str]]:
    """The points a sweep of this template may move, as name -> (key, index) into the data,
    and those it moves by default: a framework's points by name (not the pinned ones), a
    3-RPR manipulator's base points M1..M3 and platform points m1..m3 (all six)."""
    from pipeline.api import from_dict
    from pipeline.frameworks.model import Framework
    from pipeline.manipulators.model import Manipulator

    from pipeline.platforms.model import StewartGough

    model = from_dict(data, path)  # a bad template: its own message
    if isinstance(model, StewartGough):
        return dict(PLATFORM_POINTS), list(PLATFORM_POINTS)
    if isinstance(model, Manipulator):
        if model.parameters:
            raise _fail(file, f"{where}.template", f"{template!r} has symbolic parameters: "
                        "only a design with numbers can be perturbed")
        return dict(MANIPULATOR_POINTS), list(MANIPULATOR_POINTS)
    if not isinstance(model, Framework):
        raise _fail(file, f"{where}.template",
                    "must be a framework file (points and bars), a 3-RPR manipulator file or "
                    "a Stewart-Gough platform file")
    pinned = set(data.get("pinned") or [])
    names = {p: ("points", p) for p in data["points"]}
    return names, [p for p in names if p not in pinned]


def _sweep(file: str, base: Path, i: int, raw: Any) -> list[Case]:
    where = f"sweeps[{i}]"
    if not isinstance(raw, dict):
        raise _fail(file, where, "must be a table [[sweeps]]")
    unknown = set(raw) - {"template", "copies", "seed", "perturb", "points", "denominator"}
    if unknown:
        raise _fail(file, where, f"unknown key {sorted(unknown)[0]!r}")
    template = raw.get("template")
    if not isinstance(template, str):
        raise _fail(file, f"{where}.template", "must be the path of a definition file")
    path = template if Path(template).is_absolute() else str(base / template)
    try:
        is_file = Path(path).is_file()
    except OSError as e:        # a name too long for the file system, say
        raise _fail(file, f"{where}.template", f"cannot be looked up: {e.strerror}") from None
    if not is_file:
        raise _fail(file, f"{where}.template", f"{template!r} is not a file")
    data = read_toml(path)
    copies, seed = raw.get("copies"), raw.get("seed", 0)
    if isinstance(copies, bool) or not isinstance(copies, int) or not 1 <= copies <= MAX_COPIES:
        raise _fail(file, f"{where}.copies", f"must be an integer from 1 to {MAX_COPIES}")
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise _fail(file, f"{where}.seed", "must be an integer")
    perturb = _fraction(file, f"{where}.perturb", raw.get("perturb", "0"))
    den = raw.get("denominator")
    if den is None:
        den = 1000 * perturb.denominator
    elif isinstance(den, bool) or not isinstance(den, int) or not 1 <= den <= 10 ** 12:
        raise _fail(file, f"{where}.denominator", "must be an integer from 1 to 10^12")
    if perturb > 0 and int(perturb * den) == 0:
        raise _fail(file, f"{where}.denominator", f"no offset k/{den} with 0 < |k/{den}| <= "
                    f"{perturb} exists: every copy would be the template")
    movable, default = _movable_points(file, where, template, path, data)
    moved = raw.get("points", default)
    if not isinstance(moved, list) or any(not isinstance(p, str) or p not in movable
                                          for p in moved):
        raise _fail(file, f"{where}.points", "must be a list of point names of the template "
                    f"({', '.join(movable)})")
    for p in moved:
        key, index = movable[p]
        for x in data[key][index]:
            try:
                Fraction(str(x))
            except (ValueError, ZeroDivisionError):
                raise _fail(file, f"{where}.points", f"point {p} of the template has the "
                            f"coordinate {x!r}, not a rational number: only rational "
                            "coordinates can be perturbed") from None
    steps = int(perturb * den)  # offsets k/den with |k/den| <= perturb
    cases = []
    for k in range(copies):
        rng = random.Random(f"{seed}:{k}")
        copy_data = copy.deepcopy(data)
        for p in moved:
            key, index = movable[p]
            copy_data[key][index] = [str(Fraction(str(x)) + Fraction(rng.randint(-steps, steps),
                                                                     den))
                                     for x in data[key][index]]
        copy_data["name"] = f"{data.get('name', template)} (copy {k} of sweep {i})"
        for key in [k for k in copy_data if k.startswith("expect")]:
            copy_data.pop(key)   # a published value is about the template itself
        if any(key in data for key in TEMPLATE_POSE_KEYS):
            copy_data.pop("legs", None)  # the copy's leg lengths follow from its pose
        cases.append(Case(f"{_case_id(path, base)}#{i}.{k}", copy_data))
    return cases


def read_job(path: str | Path) -> Job:
    """The job in a job file (module docstring); bad input raises
    :class:`~pipeline.errors.DefinitionError` naming the file, the field and the problem."""
    file = str(path)
    data = read_toml(path)
    unknown = set(data) - TOP_KEYS
    if unknown:
        raise _fail(file, sorted(unknown)[0], f"unknown key (allowed: {', '.join(sorted(TOP_KEYS))})")
    timeout = data.get("timeout", DEFAULT_TIMEOUT)
    deadline = data.get("deadline")
    for key, value in (("timeout", timeout), ("deadline", deadline)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                                  or not 0 < value <= 7 * 24 * 3600):
            raise _fail(file, key, "must be a number of seconds, positive and at most a week")
    base = Path(file).resolve().parent
    cases = _files(file, base, data.get("inputs"))
    sweeps = data.get("sweeps", [])
    if not isinstance(sweeps, list):
        raise _fail(file, "sweeps", "must be a list of tables [[sweeps]]")
    for i, s in enumerate(sweeps):
        cases += _sweep(file, base, i, s)
    if not cases:
        raise _fail(file, "inputs", "the job names no definition (give inputs.files or sweeps)")
    ids = [c.case_id for c in cases]
    if len(set(ids)) != len(ids):
        raise _fail(file, "inputs", "a definition is named twice")
    return Job(file, str(data.get("name", Path(file).stem)), tuple(cases),
               _analyses(file, data.get("analyses")), float(timeout),
               float(deadline) if deadline is not None else None)


def directory_job(directory: str | Path, timeout: float = DEFAULT_TIMEOUT) -> Job:
    """``flexion batch DIR``: every ``*.toml`` under DIR (named relative to DIR), analysis
    order with method local."""
    base = Path(directory).resolve()
    found = sorted(str(p) for p in base.rglob("*.toml"))
    if not found:
        raise _fail(str(directory), "", "holds no .toml definition file")
    return Job(str(directory), base.name, tuple(Case(_case_id(p, base), read_toml(p))
                                                for p in found),
               (Analysis("order", ("local",)),), float(timeout))
