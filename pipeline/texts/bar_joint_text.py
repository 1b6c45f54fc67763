"""People's view of ``flexion rpr bar-joint`` (the JSON form is
:meth:`pipeline.shakiness.bar_joint.BarJointResult.to_json`)."""

from __future__ import annotations

from pathlib import Path

from pipeline.methods.results import FlexionResult
from pipeline.texts.text import answer_text, table
from pipeline.shakiness.bar_joint import BarJointConfiguration, BarJointResult, DeterminantCheck


def _determinant_lines(d: DeterminantCheck) -> list[str]:
    out = ["Rigidity determinant of the bar-joint model (seed 001's normalisation M1 = (0,0), "
           "M2 = (1,0);",
           "  M3 = (A3,B3), m_i = (a_i,b_i) in the fixed frame; 8 bars, 8 x 8 matrix of the "
           "gradients of the squared lengths)"]
    if d.status != "ok":
        return out + [f"  => {d.status}: {d.error}"]
    signs = " ".join(f"{'' if f.sign >= 0 else '(-1)'}{f.name}" for f in d.factors)
    out.append(f"  Singular factorize: det = {d.constant} * {signs}  "
               f"({'checked by expansion' if d.product_equals_determinant else 'PRODUCT DIFFERS'})")
    for f in d.factors:
        state = "= the seed's" if f.computed and f.sign == 1 else (
            "= minus the seed's" if f.computed else "NOT FOUND among the factors")
        out.append(f"  {f.name} = {f.seed}   {state}")
    for g in d.other_factors:
        out.append(f"  !! a factor the seed does not print: {g}")
    out.append("  => the factorisation " + ("agrees with the seed" if d.agrees else
                                             "DIFFERS from the seed"))
    return out


def _agreed(res: FlexionResult) -> str:
    """The agreed multiplicity, ``inf``, ``differ`` or ``-`` (no answer)."""
    if not res.answers:
        return "-"
    if not res.agree:
        return "differ"
    return "inf" if res.flexion_order == "inf" else str(res.multiplicity)


def _answer(res: FlexionResult) -> str:
    """``local 6, dual 6``: each method's multiplicity, ``inf``, or why it did not answer."""
    def one(m) -> str:
        if not m.answered:
            return answer_text(m)
        return "inf" if m.flexion_order == "inf" else str(m.multiplicity)
    return ", ".join(f"{m.method} {one(m)}" for m in res.methods)


def _configuration_lines(c: BarJointConfiguration) -> list[str]:
    r = c.region
    on = ", ".join(f"S{i + 1}" for i in range(3) if r.zero[i]) or "none"
    out = [f"{c.name}  ({c.file})",
           f"  s1 = {r.values[0].format(['a'])}, s2 = {r.values[1].format(['a'])}, "
           f"s3 = {r.values[2].format(['a'])}  (on {on})",
           f"  region {r.region}: seed 001's bound n* = {r.n_star}",
           f"  multiplicity, bar-plate model: {_answer(c.bar_plate)}",
           f"  multiplicity, bar-joint model: {_answer(c.bar_joint)}"]
    if c.predicted is not None:
        out.append(f"  product rule: 2^{r.flat_triangles} x bar-plate = {c.predicted}")
    else:
        out.append(f"  product rule: not applicable ({c.why_no_prediction})")
    if c.reaches_bound is not None:
        out.append(f"  bound n* = {r.n_star}: " + ("reached" if c.reaches_bound else
                                                   f"not reached ({_agreed(c.bar_joint)})"))
    out += [f"  !! DISAGREEMENT: {d}" for d in c.disagreements]
    return out


def bar_joint_text(res: BarJointResult) -> str:
    lines = _determinant_lines(res.determinant)
    if res.configurations:
        rows = [[c.region.region, str(c.region.n_star), _agreed(c.bar_plate),
                 _agreed(c.bar_joint),
                 "-" if c.reaches_bound is None else ("yes" if c.reaches_bound else "no"),
                 Path(c.file).name] for c in res.configurations]
        lines += ["", table(rows, ["region", "n*", "bar-plate", "bar-joint", "reached", "file"])]
    for c in res.configurations:
        lines += [""] + _configuration_lines(c)
    if res.disagreements:
        lines.append(f"\n!! {len(res.disagreements)} disagreement(s)")
    return "\n".join(lines)
