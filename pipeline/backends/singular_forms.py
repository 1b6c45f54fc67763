"""Singular scripts of ``m2scripts/flexion_rigidity.lib``: the common zeros of quadratic forms
(``commonZeroDimension``, ``linearCommonZeros``: the stress energies of a framework on its
flexes) and the real (k, n)-flexes (``realJetFlexible``).  Polynomials are printed from field
elements in generated names (``x(1..k)``, ``y(1..)``); no input is pasted."""

from __future__ import annotations

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.algebra.ring import PolyRing
from pipeline.backends.runner import reads_cas_output
from pipeline.backends.singular import NAME, library_line, ring_lines, run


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


@reads_cas_output(NAME)
def common_zero_dimension(forms: list[list[list[Poly]]], k: int, field: Field,
                          timeout: float) -> int:
    """The Krull dimension of the ideal of the forms in ``field[x(1..k)]``; 0 iff their only
    common zero over the algebraic closure is the origin."""
    script = (library_line("flexion_rigidity.lib") + ring_lines("R", f"x(1..{k})", field)
              + "ideal Q = " + ",\n  ".join(forms_text(forms, k)) + ";\n"
              + 'print("@@dimension " + string(commonZeroDimension(Q)));\n')
    return int(run(script, timeout).one("dimension"))


@reads_cas_output(NAME)
def linear_common_zeros(forms: list[list[list[Poly]]], k: int, field: Field,
                        timeout: float) -> list[str]:
    """The linear subspaces (over the field) among the components of the forms' common zero
    set, each as Singular prints its ideal; empty if there is none."""
    script = (library_line("flexion_rigidity.lib") + ring_lines("R", f"x(1..{k})", field)
              + "ideal Q = " + ",\n  ".join(forms_text(forms, k)) + ";\n"
              + "list L = linearCommonZeros(Q);\nint i;\n"
              + 'for (i = 1; i <= size(L); i++) { print("@@linear " + string(L[i])); }\n'
              + 'print("@@count " + string(size(L)));\n')
    out = run(script, timeout)
    lines = out.tags.get("linear", [])
    if int(out.one("count")) != len(lines):
        raise ValueError("the printed components do not match their count")
    return lines


@reads_cas_output(NAME)
def real_jet_flexible(ring: PolyRing, conditions: list[Poly], d: int, timeout: float) -> bool:
    """Does ``conditions = 0`` have a real zero with one of the first ``d`` variables nonzero
    (``realJetFlexible``)?  ``ring`` names the variables ``y(1..)``."""
    script = (library_line("flexion_rigidity.lib")
              + ring_lines("R", f"y(1..{ring.m})", ring.field)
              + "ideal C = " + ",\n  ".join(ring.format(c) for c in conditions) + ";\n"
              + f'print("@@flexible " + string(realJetFlexible(C, {d})));\n')
    answer = run(script, timeout).one("flexible")
    if answer not in ("0", "1"):
        raise ValueError(f"realJetFlexible printed {answer!r}")
    return answer == "1"
