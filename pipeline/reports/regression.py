"""The main job: every definition file under a folder that carries published values
(``[expect]``), analysed by every method and compared with the published flexion order.  A 3-RPR
manipulator file is checked in the bar-plate model against ``[expect]`` and in the bar-joint
model against ``[expect_bar_joint]``."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from pipeline.api import flexion_order, load
from pipeline.errors import DefinitionError
from pipeline.io.values import read_toml
from pipeline.manipulators.model import Manipulator
from pipeline.methods.registry import METHODS
from pipeline.methods.results import FlexionResult
from pipeline.texts.text import answer_text, table


@dataclass
class RegressionRow:
    """One reference file: the published value, the computed result, and the verdict."""

    file: str
    name: str
    published: int | str | None
    source: str
    result: FlexionResult | None
    error: str = ""
    model: str = ""       # "bar-joint" for the bar-joint model of a 3-RPR file

    @property
    def mismatches(self) -> list[str]:
        if self.result is None:
            return []
        return [m.method for m in self.result.answers if m.flexion_order != self.published]

    @property
    def status(self) -> str:
        if self.result is None:
            return "INVALID"
        if self.mismatches:
            return "MISMATCH"
        if not self.result.answers:
            return "NO ANSWER"
        return "ok"

    def to_json(self) -> dict[str, Any]:
        return {"file": self.file, "name": self.name, "model": self.model or None,
                "published_flexion_order": self.published,
                "source": self.source, "status": self.status, "error": self.error,
                "mismatching_methods": self.mismatches,
                "result": self.result.to_json() if self.result else None}


def reference_files(root: str | Path) -> list[Path]:
    """Framework and 3-RPR manipulator files under ``root`` (recursively) that have an
    ``[expect]`` table (linkage files, with ``[[joints]]``, and constraint-equation files, with
    ``variables``, are the job of :mod:`pipeline.reports.kinematic_regression`)."""
    out = []
    for path in sorted(Path(root).rglob("*.toml")):
        try:
            data = read_toml(path)
        except DefinitionError:
            out.append(path)  # not readable (or a folder): reported as INVALID by run_regression
            continue
        expects = "expect" in data or "expect_bar_joint" in data
        if expects and "joints" not in data and "variables" not in data:
            out.append(path)  # linkage and constraint files: pipeline.reports.kinematic_regression
    return out


REGRESS_SCHEMA = "flexion-regress/1"  # pipeline/reports/schemas/flexion-regress.schema.json


def run_regression(root: str | Path, methods: tuple[str, ...] = METHODS, timeout: float = 300.0,
                   progress: Callable[[str], None] | None = None) -> list[RegressionRow]:
    files = reference_files(root)
    rows = []
    for i, path in enumerate(files, 1):
        if progress:
            progress(f"[{i}/{len(files)}] {path}")
        try:
            model = load(path)
        except DefinitionError as e:
            rows.append(RegressionRow(str(path), path.stem, None, "", None, str(e)))
            continue
        cases = [("bar-plate", model.expect)]  # the model kind matters for 3-RPR files only
        if isinstance(model, Manipulator):
            cases.append(("bar-joint", model.expect_bar_joint))
        for kind, exp in cases:
            if exp is None:
                continue
            limit = min(timeout, exp.timeout) if exp.timeout else timeout
            label = "bar-joint" if kind == "bar-joint" else ""
            try:
                result = flexion_order(model, methods, limit, kind)
                error = ""
            except DefinitionError as e:  # e.g. M1 = M2, which only the bar-joint model refuses
                result, error = None, str(e)
            rows.append(RegressionRow(str(path), model.name, exp.flexion_order, exp.source,
                                      result, error, label))
    return rows


def regression_text(rows: list[RegressionRow], methods: tuple[str, ...] = METHODS) -> str:
    header = ["file", "published"] + [f"{m} (s)" for m in methods] + ["verdict"]
    body = []
    for r in rows:
        label = Path(r.file).name + (f" [{r.model}]" if r.model else "")
        cells = [label, "-" if r.published is None else str(r.published)]
        by_method = {m.method: m for m in (r.result.methods if r.result else [])}
        for m in methods:
            mr = by_method.get(m)
            if mr is None:
                cells.append("-")
            else:
                ans = str(mr.flexion_order) if mr.answered else answer_text(mr)
                cells.append(f"{ans} ({mr.seconds:.2f})")
        cells.append(r.status)
        body.append(cells)
    lines = [table(body, header)]
    for r in rows:
        if r.error:
            lines.append(f"{r.file}: {r.error}")
        for m in (r.result.methods if r.result else []):
            if m.message:
                lines.append(f"{Path(r.file).name} [{m.method}]: {m.message}")
    bad = [r for r in rows if r.status != "ok"]
    lines.append(f"{len(rows) - len(bad)} of {len(rows)} reference files agree with the "
                 "published flexion order" + ("" if not bad else
                 "; not ok: " + ", ".join(f"{Path(r.file).name} ({r.status})" for r in bad)))
    return "\n".join(lines)


def progress_to_stderr(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)
