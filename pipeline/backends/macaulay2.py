"""Macaulay2 back-end: a driver script that loads ``m2scripts/Flexion.m2``.

Variable names are generated (``a``, ``z1``...); coefficients are rationals printed by
:meth:`Poly.format`.  Over a number field, ``a`` is a variable and its minimal polynomial
is a generator of I and of mX.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from pipeline.algebra.field import Field
from pipeline.backends.runner import reads_cas_output, run_script, scripts_dir
from pipeline.backends.singular import GlobalAnswer
from pipeline.systems.polysystem import PolySystem

NAME = "Macaulay2"


def load_package_line() -> str:
    """Load the package Flexion from ``m2scripts/Flexion.m2`` (not from M2's own path)."""
    return f'loadPackage("Flexion", FileName => "{scripts_dir() / "Flexion.m2"}");\n'


def global_multiplicity_script(system: PolySystem) -> str:
    q = system.over_q()
    return ('<< "@@version " << version#"VERSION" << endl << flush;\n'
            + load_package_line() +
            f"R = QQ[{','.join(q.names)}];\n"
            f"I = ideal({', '.join(q.equations) if q.equations else '0_R'});\n"
            f"mX = ideal({', '.join(q.maximal_ideal)});\n"
            "printTagged globalMultiplicity(I, mX);\n"
            '<< "@@done" << endl << flush;\n')


@reads_cas_output(NAME)
def global_multiplicity(system: PolySystem, timeout: float) -> GlobalAnswer:
    """``globalMultiplicity`` of Flexion.m2: saturation, then primaryDecomposition of the
    component through X."""
    out = run_script(NAME, ["M2", "--script"], global_multiplicity_script(system), ".m2", timeout)
    iso = out.one("isolated") == "true"
    mult = out.integer("mult")
    return GlobalAnswer("saturation", out.integer("gdim"), iso, mult if iso else None,
                        out.integer("ncomp"), out.integer("ndeg"), out.seconds,
                        f"Macaulay2 {out.one('version')}")


@dataclass(frozen=True)
class UResultantAnswer:
    """``uResultant`` of Flexion.m2 for one change of coordinates (see its header)."""

    zero: bool
    route: str
    exponent: int
    degree: int
    factors: str


def _y_names(text: str) -> str:
    """Singular's ``y(3)`` as the generated M2 name ``y3`` (the text is Singular output)."""
    return re.sub(r"y\((\d+)\)", r"y\1", text)


def u_resultant_script(gens: tuple[str, ...], field: Field,
                       lines_c: list[list[int]], seeds: tuple[int, ...]) -> str:
    e = len(gens)
    ys = ",".join(f"y{i}" for i in range(1, e + 1))
    base = "QQ" if field.is_rational else f"toField(QQ[a]/({field.minpoly_text()}))"
    lines = ['<< "@@version " << version#"VERSION" << endl << flush;\n',
             'needsPackage "Resultants";\n',
             load_package_line(),
             f"K = {base};\n",
             "U = K[u0];\n",
             f"S = U[w,{ys},Join=>false];\n",
             f"G = {{{', '.join(_y_names(g) for g in gens)}}};\n"]
    first, rest = seeds[0], seeds[1:]
    for c in lines_c:
        if len(c) != e:
            raise ValueError("a line in u-space needs one coefficient per unknown")
        cl = "{" + ",".join(str(int(v)) for v in c) + "}"
        # the seed only matters for the generalised route, taken when the resultant is zero
        lines.append(f"H = uResultant(G, U, S, {cl}, {int(first)}); printTagged H;\n")
        for seed in rest:
            lines.append(f'if H#"zero" then printTagged uResultant(G, U, S, {cl}, {int(seed)});\n')
    lines.append('<< "@@done" << endl << flush;\n')
    return "".join(lines)


@reads_cas_output(NAME)
def u_resultant(gens: tuple[str, ...], field: Field, lines_c: list[list[int]],
                seeds: tuple[int, ...], timeout: float) -> tuple[list[UResultantAnswer], float, str]:
    """Macaulay U-resultant of a complete intersection primary to the origin
    (``uResultant`` of Flexion.m2) on each line ``u = (u0, c)``: one answer per line, or,
    when the resultant vanishes identically, one per seed of the generalised route (line by
    line, seed by seed)."""
    out = run_script(NAME, ["M2", "--script"],
                     u_resultant_script(gens, field, lines_c, seeds), ".m2", timeout)
    answers = [UResultantAnswer(z == "true", r, int(x), int(d), f) for z, r, x, d, f in
               zip(out.tags["zero"], out.tags["route"], out.tags["exponent"], out.tags["degree"],
                   out.tags.get("factors", [""] * len(out.tags["zero"])))]
    return answers, out.seconds, f"Macaulay2 {out.one('version')}"
