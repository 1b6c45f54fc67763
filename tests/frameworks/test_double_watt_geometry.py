"""The two double-Watt reconstructions have the singularities seed 001 describes.

Seed 001: the original double-Watt of Connelly & Servatius (second Watt linkage mirrored in
the perpendicular bisector of the midpoint bar) has a CUSP in its configuration space at X;
the guided example of the seed (second linkage point-reflected) is the tacnode case.  The
check is independent of the pipeline's algorithms: the curve germ is turned into an
isomorphic plane germ (implicit function theorem, tests/singular/branches.lib) and its
branches are counted by Hamburger-Noether expansion.  A cusp has one branch of multiplicity
2 (delta 1); a tacnode two smooth branches with a common tangent (delta 2).
"""

from __future__ import annotations

from pathlib import Path

from pipeline.backends import singular
from pipeline.frameworks.system import framework_system
from pipeline.io.framework_file import load_framework
from tests.conftest import DATA, needs_singular

LIB = Path(__file__).parent / "singular" / "branches.lib"


def branch_data(file: str) -> tuple[int, int, int]:
    system = framework_system(load_framework(DATA / file))
    # solve the arm and coupler equations for a0..a3, b1, b3 over (b0, b2):
    # z1..z8 = a0, b0, a1, b1, a2, b2, a3, b3
    order = ["z1", "z3", "z5", "z7", "z4", "z8", "z2", "z6"]
    shift = ", ".join(f"{v}+({x})" for v, x in zip(system.unknown_names(), system.point_texts()))
    script = (f'LIB "{LIB}";\n'
              f"ring r = 0,({','.join(order)}),ds;\n"
              f"ideal I0 = {', '.join(system.equation_texts())};\n"
              f"map tr = r, {_images(order, system.unknown_names(), shift)};\n"
              "ideal I = tr(I0);\n"
              "poly f0 = planeModel(I, 14);\n"
              "ring s = 0,(z2,z6),ds; poly f = imap(r, f0);\n"
              "list b = branchData(f);\n"
              'print("@@branches " + string(b[1])); print("@@delta " + string(b[2]));\n'
              'print("@@mult " + string(b[3]));\n')
    out = singular.run(script, 120)
    return int(out.one("branches")), int(out.one("delta")), int(out.one("mult"))


def _images(order: list[str], names: list[str], shift: str) -> str:
    """Images of the ring variables (in ring order) under z -> z + X."""
    by_name = dict(zip(names, shift.split(", ")))
    return ", ".join(by_name[v] for v in order)


@needs_singular
def test_original_double_watt_has_a_cusp():
    assert branch_data("double_watt_cusp_free.toml") == (1, 1, 2)


@needs_singular
def test_guided_example_is_a_tacnode():
    assert branch_data("double_watt_free.toml") == (2, 2, 2)
