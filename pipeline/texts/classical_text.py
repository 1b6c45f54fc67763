"""People's view of ``flexion classical`` and ``flexion compare`` (the JSON forms are
:meth:`pipeline.rigidity.classical.ClassicalResult.to_json` and
:meth:`pipeline.rigidity.compare.Comparison.to_json`)."""

from __future__ import annotations

from pipeline.texts.text import table
from pipeline.rigidity.classical import ClassicalResult
from pipeline.rigidity.compare import Comparison


def classical_text(res: ClassicalResult) -> str:
    """The (k, n) table with irreducibility, the three derived verdicts and the evidence."""
    out = [f"{res.name}  ({res.file})"]
    if res.status != "ok":
        return "\n".join(out + [f"  {res.status}: {res.message}"])
    rows = []
    for o in res.orders:
        n = "-" if o.largest is None else (f">= {o.largest}" if o.at_least else str(o.largest))
        irr = {True: "yes", None: "not decided", False: "no"}[o.irreducible]
        rows.append([str(o.k), n, irr if o.largest is not None else "-", o.note])
    out += ["  " + line for line in table(rows, ["k", "largest n", "irreducible", "note"]).split("\n")]
    out += [f"  classical: {res.classical}",
            f"  Gaspar-Tarnai: {res.gaspar_tarnai}",
            f"  Stachel's sequence: {res.sequence}"]
    out += [f"  [{line}]" for line in res.evidence]
    out.append(f"  ({res.seconds:.1f} s, every (k, n) up to --max-order {res.max_order})")
    return "\n".join(out)


def comparison_text(res: Comparison) -> str:
    """One table: definition -> answer, the disagreements, and the verdict."""
    out = [f"{res.name}  ({res.file})"]
    out += ["  " + line for line in table([list(r) for r in res.rows],
                                          ["definition", "answer"]).split("\n")]
    for d in res.disagreements:
        out.append(f"  !! the definitions disagree: {d}")
    out.append(f"  => {res.verdict}")
    return "\n".join(out)
