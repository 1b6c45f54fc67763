"""People's view of ``flexion infinitesimal`` (the JSON form is
:meth:`pipeline.rigidity.analysis.InfinitesimalResult.to_json`)."""

from __future__ import annotations

from pipeline.rigidity.analysis import InfinitesimalResult

SHOWN = 3  # flexes and stresses printed in full; --json has all


def _yes_no(value: bool | None) -> str:
    return "not decided" if value is None else ("yes" if value else "no")


def infinitesimal_text(res: InfinitesimalResult) -> str:
    """The answer for one framework, for people."""
    out = [f"{res.name} ({res.file})",
           f"  field {res.field}; " + ("exact" if res.exact else
                                       f"numerical, tolerance {res.tolerance:.3g}"),
           f"  rigidity matrix: {len(res.rows)} rows x {len(res.columns)} columns, rank "
           f"{res.rank}; trivial flexes {res.trivial_flexes}",
           f"  nontrivial infinitesimal flexes: {len(res.flexes)}"]
    for v in res.flexes[:SHOWN]:
        moving = {p: c for p, c in v.items() if any(x != "0" for x in c)}
        out.append("    " + "  ".join(f"{p}: ({', '.join(c)})" for p, c in moving.items()))
    if len(res.flexes) > SHOWN:
        out.append(f"    ... {len(res.flexes) - SHOWN} more (--json)")
    out.append(f"  self-stresses: {len(res.stresses)}")
    for w in res.stresses[:SHOWN]:
        out.append("    " + "  ".join(f"{lab}: {x}" for lab, x in w.items()))
    if len(res.stresses) > SHOWN:
        out.append(f"    ... {len(res.stresses) - SHOWN} more (--json)")
    so = res.second_order
    out += [f"  infinitesimally rigid: {_yes_no(res.infinitesimally_rigid)}",
            f"  prestress stable: {_yes_no(so.prestress_stable)}    second-order rigid: "
            f"{_yes_no(so.second_order_rigid)}",
            f"    criterion: {so.criterion}"]
    g = res.generic
    if g.rigid is None and g.rank is None:
        out.append(f"  generic rigidity of the graph: {g.note}")
    else:
        state = {True: "generically rigid", False: "not generically rigid",
                 None: "not decided"}[g.rigid]
        out.append(f"  generic rigidity of the graph: {state} ({g.method}: rank {g.rank} of "
                   f"{g.full})" + (f"; {g.note}" if g.note else ""))
        if len(g.components) > 1:
            out.append("    rigid components: " + "  ".join("{" + ", ".join(c) + "}"
                                                            for c in g.components))
    for note in res.notes:
        out.append(f"  note: {note}")
    out.append(f"  => {res.verdict}  ({res.seconds:.2f} s)")
    return "\n".join(out)
