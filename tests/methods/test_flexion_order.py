"""Flexion orders of the reference files, every method against the published value, and
the command line's text and JSON output."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest

from pipeline.api import flexion_order
from pipeline.io.framework_file import framework_from_dict, load_framework
from pipeline.io.values import read_toml
from pipeline.methods.registry import METHODS
from pipeline.reports.regression import reference_files
from tests.conftest import DATA, needs_m2, needs_singular

# every reference file except the known slow cases ([expect] timeout: some methods need
# minutes there; tests/methods/test_flexion23.py covers them)
FILES = sorted(p.name for p in reference_files(DATA) if "timeout" not in
               read_toml(p).get("expect", {}))


def _peels(name: str) -> bool:
    from pipeline.frameworks.peel import henneberg_peel

    return bool(henneberg_peel(load_framework(DATA / name)).peeled)


# (file, peel): the whole system for every file, and the peel's core where a point peels
# (elsewhere "peel" runs the very same system again: the double-Watts peel nothing)
WHOLE_AND_PEEL = [(n, False) for n in FILES] + [(n, True) for n in FILES if _peels(n)]


def _cases(methods: tuple[str, ...], slow: set[tuple[str, str]]) -> list:
    """(name, peel, method) cases, ``slow`` naming (file, method) pairs of the whole system
    that take 10 to 50 s: the recordings (tests/recordings/order/) and the main job check
    those files with these methods, and the test-slow set runs them live."""
    return [pytest.param(n, peel, m, id=f"{'peel' if peel else 'whole'}-{n}-{m}",
                         marks=[pytest.mark.slow] if not peel and (n, m) in slow else [])
            for n, peel in WHOLE_AND_PEEL for m in methods]


SLOW_SINGULAR = {("double_watt_cusp_free.toml", "global"), ("double_watt_free.toml", "global")}
SLOW_M2 = {(n, "global-m2") for n in ("double_watt_cusp_free.toml", "double_watt_free.toml",
                                      "double_watt_cusp_guided.toml")}


@needs_singular
@pytest.mark.parametrize("name, peel, method", _cases(("local", "global"), SLOW_SINGULAR))
def test_singular_methods_match_published(name, peel, method):
    fw = load_framework(DATA / name)
    res = flexion_order(fw, (method,), timeout=120, peel=peel)
    (m,) = res.methods
    assert m.status == "ok", m.message
    assert m.flexion_order == fw.expect.flexion_order
    if fw.expect.multiplicity is not None:
        assert m.multiplicity == fw.expect.multiplicity


@needs_m2
@pytest.mark.parametrize("name, peel, method", _cases(("global-m2",), SLOW_M2))
def test_macaulay2_matches_published(name, peel, method):
    fw = load_framework(DATA / name)
    (m,) = flexion_order(fw, (method,), timeout=300, peel=peel).methods
    assert m.status == "ok", m.message
    assert m.flexion_order == fw.expect.flexion_order


@needs_singular
def test_json_output_keys(run_cli):
    code, out, _ = run_cli("order", DATA / "flat_triangle.toml", "--method", "all", "--json")
    assert code == 0
    obj = json.loads(out)
    assert obj["flexion_order"] == 1 and obj["multiplicity"] == 2 and obj["agree"] is True
    assert set(obj["methods"]) == set(METHODS)
    for m in obj["methods"].values():
        assert {"flexion_order", "multiplicity", "seconds", "backend", "status",
                "real_branch"} <= set(m)
        assert m["backend"].split()[0] in ("Singular", "Macaulay2", "PHCpack", "msolve", "numpy")


@needs_singular
def test_text_output_says_how_infinity_was_decided(run_cli):
    code, out, _ = run_cli("order", DATA / "square_four_bar.toml")
    assert code == 0
    assert "infinity" in out and "complex dimension" in out and "not verified" in out


@needs_singular
def test_disagreement_is_shown_and_exits_1(run_cli, monkeypatch):
    import pipeline.methods.exact_local as local
    from pipeline.backends.singular import LocalGerm

    monkeypatch.setattr(local.singular, "local_germ", lambda s, t: LocalGerm(0, 3, 0.0, "fake"))
    code, out, _ = run_cli("order", DATA / "flat_triangle.toml", "--method", "all")
    assert code == 1
    assert "DISAGREEMENT" in out


@needs_singular
def test_timeout_is_reported_not_hidden(run_cli):
    code, out, _ = run_cli("order", DATA / "double_watt_guided.toml", "--method", "global",
                           "--timeout", "0.3")
    assert code == 3
    assert "timeout" in out and "time limit" in out


# ---------------------------------------------------------------------------------------
# properties: rigid motions, scaling, renaming and reordering do not change the answer;
# generic configurations are simple realizations

def flat(points: dict, pinned=None, bars=(("A", "B"), ("B", "C"), ("A", "C"))) -> dict:
    d = {"name": "t", "dimension": 2, "bars": [list(b) for b in bars],
         "points": {k: [str(c) for c in v] for k, v in points.items()}}
    if pinned:
        d["pinned"] = pinned
    return d


def _multiplicity(data: dict, method: str = "local") -> int | str:
    (m,) = flexion_order(framework_from_dict(data), (method,), 60).methods
    assert m.status == "ok", m.message
    return m.flexion_order


@needs_singular
def test_rotation_by_a_rational_angle_translation_and_scaling():
    # rotation with cos = 3/5, sin = 4/5, then scaling by 7/2 and translation by (5, -1)
    def move(p):
        x, y = Fraction(p[0]), Fraction(p[1])
        return ((3 * x - 4 * y) / 5 * Fraction(7, 2) + 5, (4 * x + 3 * y) / 5 * Fraction(7, 2) - 1)
    base = {"A": (-1, 0), "B": (0, 0), "C": (1, 0)}
    assert _multiplicity(flat(base)) == 1
    assert _multiplicity(flat({k: move(v) for k, v in base.items()})) == 1
    assert _multiplicity(flat({k: move(v) for k, v in base.items()}, pinned=["A", "C"])) == 1


@needs_singular
def test_renaming_and_reordering():
    base = {"A": (-1, 0), "B": (0, 0), "C": (1, 0)}
    renamed = {"Q": (1, 0), "P": (0, 0), "R": (-1, 0)}
    assert _multiplicity(flat(renamed, bars=(("R", "Q"), ("P", "R"), ("Q", "P")))) == 1
    assert _multiplicity(flat(base, bars=(("C", "A"), ("B", "C"), ("B", "A")))) == 1


@needs_singular
@pytest.mark.parametrize("seed", range(3))
def test_generic_braced_quadrilateral_is_a_simple_realization(seed):
    import random
    rng = random.Random(seed)
    pts = {k: (Fraction(rng.randint(-20, 20), rng.randint(1, 5)), Fraction(rng.randint(-20, 20), rng.randint(1, 5)))
           for k in "ABCD"}
    bars = (("A", "B"), ("B", "C"), ("C", "D"), ("D", "A"), ("A", "C"))
    data = flat(pts, bars=bars)
    assert _multiplicity(data, "local") == 0
    assert _multiplicity(data, "global") == 0


@needs_singular
def test_three_dimensional_tetrahedron_via_slice():
    data = {"name": "tetrahedron", "dimension": 3,
            "bars": [[p, q] for i, p in enumerate("ABCD") for q in "ABCD"[i + 1:]],
            "points": {"A": [0, 0, 0], "B": [2, 0, 0], "C": [0, 3, 0], "D": [1, 1, 4]}}
    assert _multiplicity(data, "local") == 0
    assert _multiplicity(data, "global") == 0


@needs_singular
def test_regress_command_writes_report(run_cli, tmp_path):
    import shutil
    for name in ("triangle.toml", "flat_triangle.toml", "flat_triangle_sqrt2.toml"):
        shutil.copy(DATA / name, tmp_path / name)
    code, out, _ = run_cli("regress", tmp_path, "--method", "local", "--report", tmp_path / "rep")
    assert code == 0
    assert "3 of 3 reference files agree" in out
    assert json.loads((tmp_path / "rep.json").read_text())["all_ok"] is True


@needs_singular
def test_regress_fails_on_a_wrong_published_value(run_cli, tmp_path):
    text = (DATA / "flat_triangle.toml").read_text().replace("flexion_order = 1\nmultiplicity = 2",
                                                              "flexion_order = 2\nmultiplicity = 3")
    (tmp_path / "wrong.toml").write_text(text)
    code, out, _ = run_cli("regress", tmp_path, "--method", "local", "--report", "")
    assert code == 1 and "MISMATCH" in out
