"""Singular script for the rigidity determinant of the bar-joint model of a 3-RPR manipulator
(``barJointDeterminant`` of ``m2scripts/flexion_barjoint.lib``).  The script is a fixed text:
the ring's variables are the library's coordinate names, no input is pasted."""

from __future__ import annotations

from dataclasses import dataclass

from pipeline.backends.runner import reads_cas_output
from pipeline.backends.singular import NAME, library_line, run, singular_version

VARIABLES = ("A3", "B3", "a1", "b1", "a2", "b2", "a3", "b3")

_SCRIPT = """
ring R = 0,(A3,B3,a1,b1,a2,b2,a3,b3),dp;
list D = barJointDeterminant();
print("@@determinant " + string(D[1]));
int k;
for (k = 1; k <= size(D[2][1]); k++)
{
  print("@@factor " + string(D[2][2][k]) + " " + string(D[2][1][k]));
}
"""


@dataclass(frozen=True)
class DeterminantFactors:
    """The determinant and its irreducible factors over Q as Singular prints them
    (``factors[k] = (exponent, polynomial text)``; the first is the constant)."""

    determinant: str
    factors: tuple[tuple[int, str], ...]
    seconds: float
    version: str


@reads_cas_output(NAME)
def bar_joint_determinant(timeout: float) -> DeterminantFactors:
    """Run ``barJointDeterminant`` (module docstring)."""
    out = run(library_line("flexion_barjoint.lib")
              + 'print("@@version " + string(system("version")));\n' + _SCRIPT, timeout)
    factors = []
    for line in out.tags.get("factor", []):
        exponent, text = line.split(" ", 1)
        factors.append((int(exponent), text.strip()))
    if not factors:
        raise ValueError("no factors printed")
    return DeterminantFactors(out.one("determinant"), tuple(factors), out.seconds,
                              singular_version(out))
