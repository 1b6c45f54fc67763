"""People's view of a 3-RPR shakiness hierarchy (the JSON form is
:meth:`pipeline.shakiness.hierarchy.HierarchyResult.to_json`)."""

from __future__ import annotations

from pipeline.texts.text import table
from pipeline.shakiness.hierarchy import (
    CHART_NAMES,
    POSE_DIGITS,
    FinitePart,
    HierarchyLevel,
    HierarchyResult,
    RealPose,
)

_DIM = {-1: "empty", 0: "points", 1: "curve", 2: "surface"}


def _line_text(lv: HierarchyLevel) -> str:
    d, m = lv.line
    if d < 0:
        return "not on V"
    return f"component, multiplicity {m}" if d == 0 else f"on a surface, order {m}"


def _rest_text(lv: HierarchyLevel) -> str:
    d, e = lv.rest
    if d < 0:
        return "empty"
    return f"{_DIM.get(d, f'dimension {d}')} of degree {e}" if d > 0 else f"{e} points (with multiplicity)"


def _singular_text(lv: HierarchyLevel) -> str:
    if lv.singular is None:
        return "-"
    d, n = lv.singular
    return "none" if d < 0 else (f"{n} points" if d == 0 else f"dimension {d}")


def hierarchy_text(res: HierarchyResult) -> str:
    out = [f"{res.name}  ({res.file})",
           "  shakiness hierarchy of the bar-plate model (seed 001): V_1 = V(s), "
           "V_(k+1) from the gradients of the generators added at level k"]
    if res.status != "ok" and not res.levels:
        out.append(f"  => {res.status}: {res.error}")
        return "\n".join(out)
    if res.parameters:
        out.append(f"  symbolic parameters {', '.join(res.parameters)}: every level holds for "
                   "generic values of them")
    out.append(f"  s = {res.shakiness}")
    rows = [[f"V_{lv.level}", str(lv.generators), _DIM.get(lv.dimension, str(lv.dimension)),
             str(lv.degree), _line_text(lv), _rest_text(lv), _singular_text(lv)]
            for lv in res.levels]
    out.append("  " + table(rows, ["level", "gens", "in P^3", "degree", "line q0 = q1 = 0",
                                   "off the line", "singular points (rank criterion)"]
                            ).replace("\n", "\n  "))
    for lv in res.levels:
        for part in lv.parts:
            out += _part_lines(lv, part, bool(res.parameters))
        if lv.independent is not None:
            out.append(_independent_line(lv))
    out.append(f"  stopped: {res.stopped}")
    if res.status != "ok":
        out.append(f"  => {res.status}: {res.error}")
    out += [f"  !! DISAGREEMENT: {d}" for d in res.disagreements]
    out += [f"  ?? NOT DECIDED: {d}" for d in res.undecided]
    checked = [p for lv in res.levels for part in lv.parts for p in part.poses if p.engine]
    confirmed = [p for p in checked if p.engine_multiplicity == p.expected_multiplicity]
    if checked and not res.disagreements and not res.undecided:
        out.append(f"  => every real pose checked ({len(checked)}) has multiplicity level + 1 by "
                   f"{', '.join(res.methods)}")
    elif checked:
        out.append(f"  => {len(confirmed)} of {len(checked)} real poses checked have "
                   f"multiplicity level + 1 by {', '.join(res.methods)}")
    out.append(f"  ({res.seconds:.1f} s; {res.version})")
    return "\n".join(out)


def _independent_line(lv: HierarchyLevel) -> str:
    c = lv.independent
    head = (f"  V_{lv.level} counted again by Macaulay2 (Flexion.m2: its own ideal, eliminant and "
            "Sturm count)")
    if c.error:
        return f"{head}: no count ({c.error})"
    return (f"{head}: {c.points} points off the line, {c.real_points} real "
            f"({c.seconds:.1f} s; {c.version})")


def _expected_text(p: RealPose) -> str:
    if p.on_next_level is None:
        return "V_next not computed"
    return "on V_next" if p.on_next_level else str(p.expected_multiplicity)


def _part_lines(lv: HierarchyLevel, part: FinitePart, parametric: bool) -> list[str]:
    d = part.data
    if d.separating < 0:
        why = ("real points are those of a specialisation, not counted for symbolic parameters"
               if parametric else "no separating form q2 + k q0 + k^2 q3 with k <= 30: real "
               "points not located")
        return [f"  V_{lv.level}, {CHART_NAMES[d.chart]}: {d.length} points with multiplicity, "
                f"{d.distinct} distinct; {why}"]
    out = [f"  V_{lv.level}, {CHART_NAMES[d.chart]}: {d.length} points with multiplicity, "
           f"{d.distinct} distinct; eliminant of u = "
           f"{'q2' if d.separating == 0 else f'q2 + {d.separating} q0 + {d.separating ** 2} q3'}"
           f" of degree {len(d.eliminant) - 1} (irreducible factors of degree "
           f"{', '.join(str(len(f) - 1) for f in d.factors)}); real points: {d.real_roots} "
           f"(Singular nrroots), {part.real_roots_sympy} (sympy isolation)"]
    if d.eliminant:
        lead, last = d.eliminant[-1], d.eliminant[0]
        out.append(f"    leading coefficient {lead}, constant term {last}")
    if part.poses:
        rows = []
        for p in part.poses:
            rows.append([" ".join(f"{x:+.{8}f}" for x in p.q), f"{p.angle_degrees:+.6f}",
                         f"({p.translation[0]:+.6f}, {p.translation[1]:+.6f})",
                         " ".join(f"{r:.6f}" for r in p.legs),
                         _expected_text(p),
                         "-" if p.engine is None else str(p.engine_multiplicity)])
        out.append("    " + table(rows, ["q0 q1 q2 q3 (q0^2 + q1^2 = 1)", "angle (deg)",
                                         "translation", "legs r1 r2 r3", "expected mult",
                                         "engine mult"]).replace("\n", "\n    "))
        out.append(f"    (poses known to {POSE_DIGITS} decimals from the exact root isolation; "
                   "printed rounded)")
    return out
