"""People's view of ``flexion shakiness`` (the JSON form is
:meth:`pipeline.shakiness.framework_levels.ShakinessResult.to_json`)."""

from __future__ import annotations

from pipeline.shakiness.framework_levels import ShakinessResult

LONGEST_FACTOR = 100  # characters of a factor printed in full; --json has every one whole


def _factor_text(text: str) -> str:
    if len(text) <= LONGEST_FACTOR:
        return text
    terms = text.count("+") + text.count("-") + (0 if text.startswith("-") else 1)
    return f"{text[:LONGEST_FACTOR]}... ({terms} terms; --json has it whole)"


def _dimension(d: int) -> str:
    return "empty" if d < 0 else f"dimension {d}"


def shakiness_text(res: ShakinessResult) -> str:
    """The answer for one framework, for people."""
    out = [f"{res.name} ({res.file})",
           f"  configuration space: {res.m} coordinates ({', '.join(res.coordinates)}); "
           f"{res.constraints} constraints; trivial motions {res.trivial_motions}",
           f"  generic rank of the rigidity matrix: {res.generic_rank} "
           f"({res.rank_proof or 'not proven'}); "
           + ("generically rigid" if res.generically_rigid else "generically flexible")]
    if res.factors or res.residual is not None:
        out.append("  V1 (shakiness variety): the common factor of the minors")
        for f in res.factors:
            power = f"^{f.exponent}" if f.exponent > 1 else ""
            at = "vanishes at X" if f.vanishes_at_point else "nonzero at X"
            out.append(f"    ({_factor_text(f.polynomial)}){power} = 0    [{at}]")
        if res.residual is not None:
            d, on = res.residual
            out.append(f"    and the rest of V1: {_dimension(d)}"
                       + (", through X" if on else ("" if d < 0 else ", not through X")))
    for lv in res.levels:
        regular = lv.regular_at_point(res.m)
        where = ("X not on it" if not lv.contains_point else
                 "X on it, " + ("a regular point" if regular else
                                f"not shown regular (Jacobian rank {lv.jacobian_rank}, local "
                                f"dimension {lv.local_dimension})"))
        plural = "" if lv.generators == 1 else "s"
        out.append(f"  V{lv.level}: {_dimension(lv.dimension)}, {lv.generators} generator{plural}; "
                   f"{where}  ({lv.seconds:.2f} s)")
    if res.stable_from is not None:
        out.append(f"  V{res.stable_from} = V{res.stable_from - 1}: the levels are stable")
    out.append(f"  at X: rank {res.rank_at_point}, nontrivial flexes {res.nontrivial_flexes}; "
               f"deepest level containing X: V{res.point_level}"
               + ("" if res.point_level_exact else
                  " (a singular point: the levels beyond do not apply)"
                  if res.nontrivial_flexes >= 2 else " (or deeper)"))
    out.append(f"  prediction: {res.prediction}")
    if res.engine is not None:
        e = res.engine
        order = e.flexion_order
        got = ("no answer" if order is None else
               "infinite (X flexes)" if e.multiplicity is None else f"{e.multiplicity}")
        verdict = {True: "agrees", False: "DISAGREES", None: "nothing to compare"}[res.agree]
        out.append(f"  local method: multiplicity {got}  -> {verdict}")
    if res.error:
        out.append(f"  not computed: {res.error}")
    for note in res.notes:
        out.append(f"  note: {note}")
    return "\n".join(out)
