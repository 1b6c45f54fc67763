"""The guided double-Watt file against what seed 001 prints.

Seed 001 prints the primary component I through X of the guided double-Watt (computed with
Maple).  Independently of our algorithms: every equation we build must lie in that ideal
(this confirms the pivots reconstructed in the data file), and Singular's vdim of the
seed's ideal is the multiplicity 6 the seed reports.
"""

from __future__ import annotations

from pipeline.backends import singular
from pipeline.frameworks.system import framework_system
from pipeline.io.framework_file import load_framework
from tests.conftest import DATA, needs_singular

# seed 001, "The primary decomposition (operated by MAPLE 2022) yields only one
# zero-dimensional component I containing the configuration", variables (a0,b0,...,a3,b3)
SEED_COMPONENT = """
(1+a0)^2, (a2-2)^2, (3-a2)^2+b2^2-1, (a0+3)*a1+5+(b0+1)*b1,
(a3-3)*a2+5+(b2+1)*b3, a1+a0+a3+a2, a0^2+b0^2-1,
(6-2*a3)*a2+a3^2-2*b2*b3+b3^2-10, a1^2-2*a0*a1-2*b0*b1+b1^2-1,
(a0-a2-a3-3)*a1+(3-a0+a3)*a2+(b0-b2-b3-1)*b1+(b2-b0-1)*b3-a0*a3-b0*b2-26
"""


@needs_singular
def test_our_equations_lie_in_the_seed_component_of_multiplicity_6():
    system = framework_system(load_framework(DATA / "double_watt_guided.toml"))
    # our unknowns z1..z8 are x_M0, y_M0, ..., x_M3, y_M3 = a0, b0, ..., a3, b3
    assert system.unknown_labels == ("x_M0", "y_M0", "x_M1", "y_M1", "x_M2", "y_M2", "x_M3", "y_M3")
    seed = SEED_COMPONENT
    for i, v in enumerate(["a0", "b0", "a1", "b1", "a2", "b2", "a3", "b3"], start=1):
        seed = seed.replace(v, f"z{i}")
    script = (
        "ring R = 0,(z1,z2,z3,z4,z5,z6,z7,z8),dp;\n"
        f"ideal S = std(ideal({seed}));\n"
        f"ideal ours = {', '.join(system.equation_texts())};\n"
        'print("@@inside " + string(size(reduce(ours, S)) == 0));\n'
        'print("@@vdim " + string(vdim(S)));\n'
        'print("@@dim " + string(dim(S)));\n'
    )
    out = singular.run(script, 60)
    assert out.one("inside") == "1"
    assert out.one("dim") == "0"
    assert out.one("vdim") == "6"
