"""Macaulay2 back-end: a driver script that loads ``m2scripts/flexion.m2``.

Variable names are generated (``a``, ``z1``...); coefficients are rationals printed by
:meth:`Poly.format`.  Over a number field, ``a`` is a variable and its minimal polynomial
is a generator of I and of mX.
"""

from __future__ import annotations

from ..polysystem import PolySystem
from .runner import run_script, scripts_dir
from .singular import GlobalAnswer

NAME = "Macaulay2"


def global_multiplicity_script(system: PolySystem) -> str:
    names = system.unknown_names()
    gens = system.equation_texts()
    mX = system.maximal_ideal_texts()
    if system.field is not None:
        names = ["a"] + names
        gens = gens + [system.minpoly_text()]
        mX = [system.minpoly_text()] + mX
    lib = scripts_dir() / "flexion.m2"
    return (f'<< "@@version " << version#"VERSION" << endl << flush;\n'
            f'load "{lib}";\n'
            f"R = QQ[{','.join(names)}];\n"
            f"I = ideal({', '.join(gens) if gens else '0_R'});\n"
            f"mX = ideal({', '.join(mX)});\n"
            "printTagged globalMultiplicity(I, mX);\n"
            '<< "@@done" << endl << flush;\n')


def global_multiplicity(system: PolySystem, timeout: float) -> GlobalAnswer:
    """``globalMultiplicity`` of flexion.m2: saturation, then primaryDecomposition of the
    component through X."""
    out = run_script(NAME, ["M2", "--script"], global_multiplicity_script(system), ".m2", timeout)
    iso = out.one("isolated") == "true"
    mult = int(out.one("mult"))
    return GlobalAnswer("saturation", int(out.one("gdim")), iso, mult if iso else None,
                        int(out.one("ncomp")), int(out.one("ndeg")), out.seconds,
                        f"Macaulay2 {out.one('version')}")
