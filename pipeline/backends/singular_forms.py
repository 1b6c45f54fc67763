"""Singular scripts of ``m2scripts/flexion_rigidity.lib``: the common zeros of quadratic forms
(``commonZeroDimension``, ``linearCommonZeros``: the stress energies of a framework on its
flexes) and the real (k, n)-flexes (``realJetFlexible``).  Polynomials are printed from field
elements in generated names (``x(1..k)``, ``y(1..)``); no input is pasted."""

from __future__ import annotations

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing
from pipeline.backends.runner import reads_cas_output
from pipeline.backends.singular import NAME, ideal_text, library_line, ring_lines, run
from pipeline.backends.transcript import taped


def forms_text(forms: list[list[list[Poly]]], k: int) -> list[str]:
    """Each symmetric k x k matrix M as the polynomial ``sum_ab M[a][b] x(a) x(b)``."""
    out = []
    for m in forms:
        terms = []
        for a in range(k):
            for b in range(a, k):
                c = m[a][b] if a == b else m[a][b] * 2
                if not c.is_zero():
                    terms.append(f"({c.format(['a'])})*x({a + 1})*x({b + 1})")
        out.append("+".join(terms) or "0")
    return out


@taped("singular_forms.common_zeros")
@reads_cas_output(NAME)
def common_zeros(forms: list[list[list[Poly]]], k: int, field: Field,
                 timeout: float) -> tuple[int, list[str]]:
    """In one Singular run: the Krull dimension of the ideal of the forms in
    ``field[x(1..k)]`` (0 iff their only common zero over the algebraic closure is the origin,
    ``commonZeroDimension``) and, when it is positive, the linear subspaces over the field
    among the components of the common zeros (``linearCommonZeros``), each as Singular prints
    its ideal."""
    script = (library_line("flexion_rigidity.lib") + ring_lines("R", f"x(1..{k})", field)
              + f"ideal Q = {ideal_text(forms_text(forms, k))};\n"
              + "int d = commonZeroDimension(Q);\n"
              + 'print("@@dimension " + string(d));\n'
              + "list L;\nint i;\n"
              + "if (d > 0) { L = linearCommonZeros(Q); }\n"
              + 'for (i = 1; i <= size(L); i++) { print("@@linear " + string(L[i])); }\n'
              + 'print("@@count " + string(size(L)));\n')
    out = run(script, timeout)
    lines = out.tags.get("linear", [])
    if int(out.one("count")) != len(lines):
        raise ValueError("the printed components do not match their count")
    return int(out.one("dimension")), lines


@taped("singular_forms.real_jet_flexible")
@reads_cas_output(NAME)
def real_jet_flexible(ring: PolyRing, conditions: list[Poly], d: int, timeout: float) -> bool:
    """Does ``conditions = 0`` have a real zero with one of the first ``d`` variables nonzero
    (``realJetFlexible``)?  ``ring`` names the variables ``y(1..)``."""
    script = (library_line("flexion_rigidity.lib")
              + ring_lines("R", f"y(1..{ring.m})", ring.field)
              + f"ideal C = {ideal_text([ring.format(c) for c in conditions])};\n"
              + f'print("@@flexible " + string(realJetFlexible(C, {d})));\n')
    answer = run(script, timeout).one("flexible")
    if answer not in ("0", "1"):
        raise ValueError(f"realJetFlexible printed {answer!r}")
    return answer == "1"
