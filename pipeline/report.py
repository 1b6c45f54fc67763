"""Text tables for people (the JSON form is ``FlexionResult.to_json``)."""

from __future__ import annotations

from .results import INF, FlexionResult, MethodResult


def answer_text(m: MethodResult) -> str:
    if not m.answered:
        return m.status
    if m.infinite:
        d = f" (local dim {m.local_dimension})" if m.local_dimension else ""
        return f"infinity{d}"
    return f"order {m.flexion_order}"


def table(rows: list[list[str]], header: list[str]) -> str:
    widths = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()
    return "\n".join([line(header), line(["-" * w for w in widths])] + [line(r) for r in rows])


def flexion_text(res: FlexionResult) -> str:
    out = [f"{res.name}  ({res.file})",
           f"  system: {res.unknowns} unknowns, {res.equations} equations over {res.field}",
           f"  trivial motions: {res.trivial_motions}"]
    rows = [[m.method, m.backend or "-", answer_text(m),
             "-" if m.multiplicity is None else str(m.multiplicity), f"{m.seconds:.3f}"]
            for m in res.methods]
    out.append("  " + table(rows, ["method", "backend", "answer", "mult", "seconds"]).replace("\n", "\n  "))
    for m in res.methods:
        for e in m.evidence:
            out.append(f"  [{m.method}] {e}")
        if m.message:
            out.append(f"  [{m.method}] could not answer: {m.message}")
    n = len(res.answers)
    if not res.agree:
        out.append("  !! DISAGREEMENT: " + "; ".join(
            f"{m.method} says {answer_text(m)}" for m in res.answers))
    elif n == 0:
        out.append("  => no method answered")
    elif res.flexion_order == INF:
        out.append(f"  => flexion order infinity: X lies on a component of complex dimension >= 1 "
                   f"({n} of {len(res.methods)} methods); real branch through X: {res.real_branch}")
    else:
        out.append(f"  => flexion order {res.flexion_order} (multiplicity {res.multiplicity}): "
                   f"{n} of {len(res.methods)} methods answered and agree")
    return "\n".join(out)
