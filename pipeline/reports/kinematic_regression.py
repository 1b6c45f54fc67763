"""The second part of the main job: every linkage and constraint-equation file under a
folder with published values (``[expect]``), analysed by ``flexion linkage`` and compared
value by value: delta_diff, delta_loc, the shakiness order, the singularity statements and
the printed cones (as sets over C, :func:`pipeline.reports.published_cones.same_component_sets`).

A published delta_loc or singularity statement is compared with the proven value, or, when
the tool gives it only under ``C^K V = K^kappa``, with that value (the row says so: "if
stable").  Files with symbolic parameters are analysed up to their highest published cone
(higher orders over Q(a, b) can take minutes).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from pipeline.api import kinematic_analysis
from pipeline.backends.runner import CasError
from pipeline.cspaces.model import ConstraintSpace
from pipeline.errors import DefinitionError
from pipeline.io.definition import definition_kind, model_from_dict
from pipeline.io.values import read_toml
from pipeline.kinematics import DEFAULT_MAX_ORDER
from pipeline.kinematics.results import LinkageResult, Verdict
from pipeline.linkages.model import SINGULARITY_FLAGS
from pipeline.reports.published_cones import same_component_sets
from pipeline.texts.text import table


@dataclass
class KinematicCheck:
    """One published value against the computed one: ``ok`` is True, False, or None when the
    tool does not decide the value (it says why in ``computed``)."""

    what: str
    published: Any
    computed: Any
    ok: bool | None
    note: str = ""

    def to_json(self) -> dict[str, Any]:
        return {"what": self.what, "published": self.published, "computed": self.computed,
                "ok": self.ok, "note": self.note}


@dataclass
class KinematicRow:
    file: str
    name: str
    source: str
    result: LinkageResult | None
    checks: list[KinematicCheck] = field(default_factory=list)
    error: str = ""

    @property
    def status(self) -> str:
        """``INVALID``, ``MISMATCH`` (a value differs), ``NOT DECIDED`` (the tool leaves a
        published value open, saying why; not a failure) or ``ok``."""
        if self.result is None:
            return "INVALID"
        if any(c.ok is False for c in self.checks):
            return "MISMATCH"
        if any(c.ok is None for c in self.checks):
            return "NOT DECIDED"
        return "ok"

    @property
    def failed(self) -> bool:
        return self.status in ("INVALID", "MISMATCH")

    def to_json(self) -> dict[str, Any]:
        return {"file": self.file, "name": self.name, "source": self.source,
                "status": self.status, "error": self.error,
                "checks": [c.to_json() for c in self.checks],
                "result": self.result.to_json() if self.result else None}


def kinematic_reference_files(root: str | Path) -> list[Path]:
    """Linkage (``[[joints]]``) and constraint-equation (``variables``) files under ``root``
    with an ``[expect]`` table."""
    out = []
    for path in sorted(Path(root).rglob("*.toml")):
        try:
            data = read_toml(path)
        except DefinitionError:
            continue  # the framework part reports unreadable files
        if "expect" in data and definition_kind(data) in ("linkage", "constraints"):
            out.append(path)
    return out


def _value(res: LinkageResult, key: str) -> tuple[Any, str]:
    """The proven value of ``key``, else the value under C^K V = K^kappa (noted)."""
    v = getattr(res, key)
    if key in ("delta_loc", "shaky_order"):
        return v, "" if res.kappa_proven else "if stable"
    if isinstance(v, Verdict) and v.value is not None:
        return v.value, ""
    if res.if_stable and key in res.if_stable:
        w = res.if_stable[key]
        return (w.value if w.value is not None else w.reason or None), "if stable"
    return (None if v is None else v.reason or None), ""


def regression_order(model: Any) -> int:
    """The highest cone the main job computes for ``model``: the default, or with symbolic
    parameters the highest published cone (each order over Q(p) is one more Singular run)."""
    if isinstance(model, ConstraintSpace) or not model.parameters:
        return DEFAULT_MAX_ORDER
    return max((c.order for c in model.expect.cones), default=DEFAULT_MAX_ORDER)


def check_kinematic_file(path: Path, timeout: float = 300.0) -> KinematicRow:
    """Analyse one file and compare every published value (module docstring)."""
    try:
        model = model_from_dict(read_toml(path), str(path))
        res = kinematic_analysis(model, regression_order(model), timeout)
    except DefinitionError as e:
        return KinematicRow(str(path), path.stem, "", None, error=str(e))
    return kinematic_row(path, model, res)


def kinematic_row(path: Path, model: Any, res: LinkageResult) -> KinematicRow:
    """Every published value of ``model`` against the analysis ``res`` (module docstring);
    the published cones are compared as sets of components over C by Singular."""
    if isinstance(model, ConstraintSpace):
        cones, flags = [], ("c_space_singularity", "kinematic_singularity")
    else:
        cones, flags = model.expect.cones, SINGULARITY_FLAGS
    exp = model.expect
    row = KinematicRow(str(path), model.name, exp.source, res)
    acceptable = res.status == "ok" or (getattr(model, "parameters", ()) and
                                        res.status == "not-stabilised")
    if not acceptable:
        row.checks.append(KinematicCheck("analysis", "ok", res.status, False, res.message))
        return row
    for key in ("delta_diff", "delta_loc", "shaky_order") + flags:
        published = getattr(exp, key)
        if published is None:
            continue
        computed, note = _value(res, key) if key != "delta_diff" else (res.delta_diff, "")
        if isinstance(computed, str) or computed is None:
            row.checks.append(KinematicCheck(key, published, "not decided", None,
                                             str(computed or "")[:200]))
            continue
        row.checks.append(KinematicCheck(key, published, computed, computed == published
                                         and type(computed) is type(published), note))
    by_order = {c.order: c for c in res.cones}
    for pub in cones:
        # the computation stops after the first cone {0}: every higher cone is {0} too
        cone = by_order.get(pub.order, res.cones[-1] if res.cones else None)
        if cone is None or (pub.order not in by_order and cone.real_dimension != 0):
            row.checks.append(KinematicCheck(f"K^{pub.order}", "printed", "not computed", False))
            continue
        try:
            same = same_component_sets(model, pub.components, cone.components)
        except CasError as e:
            row.checks.append(KinematicCheck(f"K^{pub.order}", "printed", "not compared", False,
                                             str(e)))
            continue
        row.checks.append(KinematicCheck(f"K^{pub.order}", f"{len(pub.components)} component(s)",
                                         f"{len(cone.components)} component(s)", same,
                                         "" if same else "different sets over C"))
    return row


def run_kinematic_regression(root: str | Path, timeout: float = 300.0,
                             progress: Callable[[str], None] | None = None) -> list[KinematicRow]:
    files = kinematic_reference_files(root)
    rows = []
    for i, path in enumerate(files, 1):
        if progress:
            progress(f"[linkage {i}/{len(files)}] {path}")
        rows.append(check_kinematic_file(path, timeout))
    return rows


def kinematic_regression_text(rows: list[KinematicRow]) -> str:
    body = []
    for r in rows:
        checks = "; ".join(f"{c.what} {c.computed}"
                           + (f" ({c.note})" if c.note and c.ok is not None else "")
                           + ("" if c.ok else f" (published {c.published})") for c in r.checks)
        seconds = f"{r.result.seconds:.2f}" if r.result else "-"
        body.append([Path(r.file).name, seconds, checks or r.error, r.status])
    lines = [table(body, ["file", "seconds", "published values, computed", "verdict"])]
    for r in rows:
        if r.error:
            lines.append(f"{r.file}: {r.error}")
    bad = [r for r in rows if r.failed]
    open_ = [r for r in rows if r.status == "NOT DECIDED"]
    lines.append(f"{len(rows) - len(bad)} of {len(rows)} linkage and constraint files agree with "
                 "their published values" + ("" if not bad else "; not ok: " + ", ".join(
                     f"{Path(r.file).name} ({r.status})" for r in bad))
                 + ("" if not open_ else "; some values not decided by the tool in "
                    + ", ".join(Path(r.file).name for r in open_)))
    return "\n".join(lines)
