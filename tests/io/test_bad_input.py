"""Every rejected file gets one clear message naming the file, the field and the problem,
exit status 2, and nothing is sent to a computer algebra system."""

from __future__ import annotations

import pytest

import pipeline.backends.runner as runner

GOOD = """
name = "flat triangle"
dimension = 2
pinned = ["A", "C"]
bars = [["A", "B"], ["B", "C"]]
equations = []
[points]
A = [-1, 0]
B = [0, 0]
C = [1, 0]
"""


@pytest.fixture(autouse=True)
def no_cas(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("a CAS was started for an invalid file")
    monkeypatch.setattr(runner.subprocess, "Popen", refuse)


CASES = [
    ("toml syntax", "name = \n", "", "TOML syntax error"),
    ("unknown key", "colour = 'red'\n" + GOOD, "colour", "unknown key"),
    ("unknown point in bar", GOOD.replace('["B", "C"]]', '["B", "D"]]'), "bars[1]", "unknown point 'D'"),
    ("unknown pinned", GOOD.replace('pinned = ["A", "C"]', 'pinned = ["A", "Z"]'), "pinned", "unknown point 'Z'"),
    ("coordinate count", GOOD.replace("B = [0, 0]", "B = [0, 0, 1]"), "points.B", "expected 2 coordinates, got 3"),
    ("float", GOOD.replace("B = [0, 0]", "B = [0.5, 0]"), "points.B[0]", "float 0.5 is not exact"),
    ("bad number", GOOD.replace("B = [0, 0]", 'B = ["1/", 0]'), "points.B[0]", "cannot read '1/'"),
    ("zero length", GOOD.replace("C = [1, 0]", "C = [0, 0]").replace('pinned = ["A", "C"]', 'pinned = ["A"]'),
     "bars[1]", "length zero"),
    ("duplicate bar", GOOD.replace('["B", "C"]]', '["B", "C"], ["C", "B"]]'), "bars[2]", "duplicate bar"),
    ("equation residual", GOOD.replace("equations = []", 'equations = ["x_B - 1/3"]'), "equations[0]",
     "does not satisfy 'x_B - 1/3' = 0: the residual at X is -1/3"),
    ("equation symbol", GOOD.replace("equations = []", 'equations = ["x_Q"]'), "equations[0]", "unknown symbol 'x_Q'"),
    ("z in the plane", GOOD.replace("equations = []", 'equations = ["z_B"]'), "equations[0]", "unknown symbol 'z_B'"),
    ("dimension", GOOD.replace("dimension = 2", "dimension = 4"), "dimension", "must be 2 or 3"),
    ("derived not affine", GOOD + '[derived]\nN = "A + B"\n', "derived.N", "sum to 2, not 1"),
    ("negative sqrt", GOOD.replace("B = [0, 0]", 'B = ["sqrt(-1)", 0]'), "points.B[0]", "must be real"),
    ("pinning leaves rotation", GOOD.replace('pinned = ["A", "C"]', 'pinned = ["A"]'), "pinned", "leave rigid motions"),
    ("expect without source", GOOD + "[expect]\nflexion_order = 1\n", "expect.source", "citation"),
    ("expect inconsistent", GOOD + "[expect]\nflexion_order = 1\nmultiplicity = 3\nsource = 'x'\n",
     "expect", "not multiplicity 3 minus 1"),
    ("self bar", GOOD.replace('["B", "C"]]', '["B", "B"]]'), "bars[1]", "joins 'B' to itself"),
]


@pytest.mark.parametrize("label, text, field, problem", CASES, ids=[c[0] for c in CASES])
def test_rejected_with_one_message(label, text, field, problem, write_toml, run_cli):
    path = write_toml(text)
    code, out, err = run_cli("order", path)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(path) in lines[0]
    if field:
        assert f": {field}: " in lines[0]
    assert problem in lines[0]


def test_missing_file(run_cli, tmp_path):
    code, _, err = run_cli("order", tmp_path / "nope.toml")
    assert code == 2 and "cannot read the file" in err


def test_generated_names_only(write_toml):
    """Point names that are CAS keywords never appear in a script."""
    from pipeline.backends import macaulay2, singular
    from pipeline.frameworks.system import framework_system
    from pipeline.io.framework_file import load_framework

    text = (GOOD.replace('"A"', '"LIB"').replace('"C"', '"quit"').replace('"B"', '"ring"')
            .replace("B = ", "ring = ").replace("A = ", "LIB = ").replace("C = ", "quit = "))
    system = framework_system(load_framework(write_toml(text)))
    for script in (singular.local_germ_script(system), singular.global_multiplicity_script(system),
                   macaulay2.global_multiplicity_script(system)):
        body = script.split("\n", 2)[2]  # after the library line and the version line
        assert "LIB" not in body and "ring " not in body.replace("ring R =", "")
        assert body.count("quit") == 0
