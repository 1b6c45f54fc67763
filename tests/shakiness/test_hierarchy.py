"""The shakiness hierarchy of a 3-RPR design against the values published in seed 001
(data/manipulators/seed001_design.toml, [expect_hierarchy], with its citation), and the
real poses of its finite level against the flexion-order methods."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest

from pipeline.io.values import read_toml
from tests.conftest import REPO, needs_m2, needs_singular, validate_json

SEED = REPO / "data" / "manipulators" / "seed001_design.toml"
PUBLISHED = read_toml(SEED)["expect_hierarchy"]


@pytest.fixture(scope="module")
def seed_hierarchy():
    import contextlib
    import io

    from pipeline.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["rpr", "hierarchy", str(SEED), "--json", "--levels", "4"])
    return code, json.loads(out.getvalue())


@needs_singular
def test_the_json_follows_its_schema(seed_hierarchy):
    code, obj = seed_hierarchy
    validate_json(obj, "rpr-hierarchy")
    assert code == 0 and obj["status"] == "ok" and obj["disagreements"] == []


@needs_singular
def test_every_published_value_of_the_seed_example(seed_hierarchy):
    from pipeline.api import load
    from pipeline.reports.hierarchy_regression import hierarchy_checks
    from pipeline.shakiness.hierarchy import shakiness_hierarchy

    # the published values, compared one by one (the regression's own comparison)
    result = shakiness_hierarchy(load(SEED), 4, 600, check_poses=False)
    checks = {c.what: c for c in hierarchy_checks(result, PUBLISHED)}
    # without the engine check the leg lengths are still given: |R m_i + t - M_i| > 0 here
    assert all(min(p.legs) > 0 for p in result.levels[2].parts[0].poses)
    unchecked = {"v3_real_pose_multiplicity"}  # needs the engine (the test below)
    assert all(c.ok for c in checks.values() if c.what not in unchecked), checks
    # and the raw numbers: V2 = curve of degree 18 = 14 + the line with multiplicity 4
    _, obj = seed_hierarchy
    v = {lv["level"]: lv for lv in obj["levels"]}
    assert (v[2]["dimension"], v[2]["degree"]) == (1, PUBLISHED["v2_degree"])
    assert v[2]["line"] == {"local_dimension": 0, "multiplicity": PUBLISHED["v2_line_multiplicity"]}
    assert v[2]["rest"] == {"dimension": 1, "degree": PUBLISHED["v2_rest_degree"]}
    assert v[2]["singular_points"]["dimension"] == -1          # "g does not contain any singular points"
    assert v[3]["line"]["multiplicity"] == PUBLISHED["v3_line_multiplicity"]
    assert v[3]["distinct_points"] == PUBLISHED["v3_points"]
    chart = v[3]["charts"][0]
    assert chart["real_points"] == chart["real_points_sympy"] == PUBLISHED["v3_real_points"]
    # the five printed coefficients, up to one common factor
    coeffs = [Fraction(c) for c in chart["eliminant"]]
    pub = {int(k): Fraction(x) for k, x in PUBLISHED["eliminant_coefficients"].items()}
    assert len(coeffs) == 33
    assert all(coeffs[k] * pub[0] == coeffs[0] * x for k, x in pub.items())


@needs_singular
def test_each_real_pose_of_v3_has_four_coinciding_realizations(seed_hierarchy):
    # seed 001's theorem: a pose on V_3 and not on V_4 has multiplicity 4; V_4 is empty off
    # the line, so all 10 real poses; the numerical methods of the engine decide it
    _, obj = seed_hierarchy
    v4 = obj["levels"][3]
    assert v4["rest"]["dimension"] == -1
    poses = obj["levels"][2]["charts"][0]["real_poses"]
    assert len(poses) == 10
    for p in poses:
        assert abs(p["q"][0] ** 2 + p["q"][1] ** 2 - 1) < 1e-12
        assert p["expected_multiplicity"] == p["engine_multiplicity"] == PUBLISHED["v3_real_pose_multiplicity"]
        assert {m["multiplicity"] for m in p["engine"]["methods"].values()} == {4}


@needs_singular
@needs_m2
def test_macaulay2_counts_the_seeds_v3_again(seed_hierarchy):
    # Flexion.m2 builds the levels itself and counts by its own eliminant and Sturm's theorem
    _, obj = seed_hierarchy
    count = obj["levels"][2]["independent_count"]
    assert count["error"] == "" and count["backend"].startswith("Macaulay2")
    assert (count["points"], count["real_points"]) == (PUBLISHED["v3_points"],
                                                      PUBLISHED["v3_real_points"])
    assert all(lv["independent_count"] is None for i, lv in enumerate(obj["levels"]) if i != 2)


@needs_singular
def test_a_different_independent_count_is_a_disagreement(monkeypatch):
    from pipeline.api import load
    from pipeline.backends.macaulay2_rpr import ChartCount, IndependentCount
    from pipeline.backends.runner import CasNotFound
    from pipeline.shakiness import hierarchy

    def wrong(design, level, timeout):
        return IndependentCount(level, (ChartCount(0, 32, 12), ChartCount(-1, 0, 0)), 0.1, "M2")

    monkeypatch.setattr(hierarchy, "independent_finite_points", wrong)
    monkeypatch.setattr(hierarchy, "_check_poses", lambda *a: None)
    result = hierarchy.shakiness_hierarchy(load(SEED), 3, 600, check_poses=True)
    assert result.disagreements == ["level 3: Macaulay2's independent count finds 32 points off "
                                    "the line, 12 real; Singular's 32, 10"]
    # the main job fails such a row even where every published value matches
    from pipeline.reports.hierarchy_regression import hierarchy_checks

    checks = {c.what: c for c in hierarchy_checks(result, {"v3_points": 32})}
    assert checks["v3_points"].ok and checks["cross-checks"].ok is False

    def missing(design, level, timeout):
        raise CasNotFound("Macaulay2", "M2 is not on PATH")

    monkeypatch.setattr(hierarchy, "independent_finite_points", missing)
    result = hierarchy.shakiness_hierarchy(load(SEED), 3, 600, check_poses=True)
    assert result.disagreements == []
    assert "not-installed" in result.levels[2].independent.to_json()["error"]
    validate_json(result.to_json(), "rpr-hierarchy")


@needs_singular
def test_a_pose_the_engine_cannot_decide_is_not_a_disagreement(monkeypatch, run_cli):
    from pipeline.api import load
    from pipeline.methods.results import FlexionResult, MethodResult
    from pipeline.reports.hierarchy_regression import hierarchy_checks
    from pipeline.shakiness import hierarchy

    def undecided(file, name, system, methods, timeout, kind):
        return FlexionResult(file, name, 4, 4, "Q(a)", "", [
            MethodResult("dual", status="not-decided", message="no clear singular-value gap")],
            kind)

    monkeypatch.setattr(hierarchy, "flexion_order_of_system", undecided)
    monkeypatch.setattr(hierarchy, "_recount_first_finite_level", lambda *a: None)
    result = hierarchy.shakiness_hierarchy(load(SEED), 4, 600, check_poses=True)
    assert result.disagreements == [] and len(result.undecided) == 10
    assert "dual not-decided (no clear singular-value gap)" in result.undecided[0]
    checks = {c.what: c for c in hierarchy_checks(result, PUBLISHED)}
    assert checks["cross-checks"].ok is None and checks["v3_points"].ok


@needs_singular
def test_a_real_pose_from_the_hierarchy_realizes_its_leg_lengths():
    # independent of the CAS: place the platform by the printed pose (angle, translation) and
    # measure the legs directly; they must be those reported
    import math

    from pipeline.api import load
    from pipeline.shakiness.hierarchy import shakiness_hierarchy

    result = shakiness_hierarchy(load(SEED), 3, 600, check_poses=True, methods=("dual",))
    pose = result.levels[2].parts[0].poses[0]
    phi = math.radians(pose.angle_degrees)
    tx, ty = pose.translation
    base, platform = [(0, 0), (3, 0), (1, 3)], [(0, 0), (1, 0), (2, 1)]
    for (A, B), (a, b), r in zip(base, platform, pose.legs):
        x, y = math.cos(phi) * a - math.sin(phi) * b + tx, math.sin(phi) * a + math.cos(phi) * b + ty
        assert math.hypot(x - A, y - B) == pytest.approx(r, rel=1e-9)


def test_a_design_with_radicals_is_refused(run_cli, write_toml):
    path = write_toml('name = "d"\nbase = [[0, 0], ["sqrt(2)", 0], [1, 3]]\n'
                      'platform = [[0, 0], [1, 0], [2, 1]]\n')
    code, out, err = run_cli("rpr", "hierarchy", path)
    assert code == 2 and out == "" and "rational coordinates" in err and err.count("\n") == 1


@pytest.mark.parametrize("args, problem", [(["--levels", "0"], "--levels: must be"),
                                           (["--methods", "local,nope"], "--methods: unknown")])
def test_bad_options(run_cli, write_toml, args, problem):
    path = write_toml('name = "d"\nbase = [[0, 0], [3, 0], [1, 3]]\nplatform = [[0, 0], [1, 0], [2, 1]]\n')
    code, _, err = run_cli("rpr", "hierarchy", path, *args)
    assert code == 2 and problem in err


def test_a_framework_file_is_not_a_design(run_cli):
    code, _, err = run_cli("rpr", "hierarchy", REPO / "data" / "frameworks" / "triangle.toml")
    assert code == 2 and "not a 3-RPR manipulator file" in err


@needs_singular
def test_the_last_level_computed_is_not_judged(run_cli):
    # --levels 3 stops before V_4: whether a real pose of V_3 lies on V_4 is not known, so it
    # gets no expected multiplicity and no engine check (a design with a pose on V_4 would
    # otherwise be reported as a disagreement)
    code, out, _ = run_cli("rpr", "hierarchy", SEED, "--levels", "3", "--json")
    obj = json.loads(out)
    validate_json(obj, "rpr-hierarchy")
    poses = [p for c in obj["levels"][2]["charts"] for p in c["real_poses"]]
    assert code == 0 and len(poses) == PUBLISHED["v3_real_points"]
    assert all(p["on_next_level"] is None and p["expected_multiplicity"] is None
               and p["engine"] is None for p in poses)
    assert "level limit 3" in obj["stopped"]


@needs_singular
def test_a_run_stopped_by_its_time_limit_keeps_the_levels_it_finished(monkeypatch):
    # the script's real output cut after V_1 stands for a run killed during V_2
    from pipeline.api import load
    from pipeline.backends import singular_rpr
    from pipeline.backends.runner import CasTimeout
    from pipeline.shakiness.hierarchy import rational_design, shakiness_hierarchy

    design = rational_design(load(SEED))
    full = singular_rpr.run(singular_rpr.hierarchy_script(design, 2), 120).stdout
    cut = full[:full.index("\n", full.index("@@1:ms")) + 1] + "@@2:generators 5\n"

    def stopped(script, timeout):
        raise CasTimeout("Singular", f"no answer within the time limit of {timeout:g} s", cut)

    monkeypatch.setattr(singular_rpr, "run", stopped)
    res = shakiness_hierarchy(load(SEED), 6, 30, check_poses=False)
    assert res.status == "timeout" and "time limit" in res.error
    assert [lv.level for lv in res.levels] == [1] and res.levels[0].degree == 4
    assert "while computing V_2" in res.stopped


FAMILY = """name = "seed 001 design with M2 = (h, 0)"
parameters = ["h"]
base = [[0, 0], ["h", 0], [1, 3]]
platform = [[0, 0], [1, 0], [2, 1]]
"""


@needs_singular
def test_a_design_with_a_parameter(run_cli, write_toml):
    # the seed's design with M2 = (h, 0): for generic h the levels V_1, V_2 must be those of a
    # random specialisation h = 17/5 computed over Q (another path: no ring parameters), and
    # of the seed's own h = 3 (published); s specialised at h = 3 is -512 x the printed quartic
    import sympy

    code, out, _ = run_cli("rpr", "hierarchy", write_toml(FAMILY), "--levels", "2", "--json")
    family = json.loads(out)
    assert code == 0 and family["parameters"] == ["h"]
    special = write_toml(FAMILY.replace('parameters = ["h"]\n', "").replace('"h"', '"17/5"'),
                         "special.toml")
    code, out, _ = run_cli("rpr", "hierarchy", special, "--levels", "2", "--json")
    assert code == 0
    shape = lambda obj: [(lv["degree"], lv["line"], lv["rest"]) for lv in obj["levels"]]  # noqa: E731
    assert shape(family) == shape(json.loads(out))
    v2 = family["levels"][1]
    assert (v2["degree"], v2["line"]["multiplicity"], v2["rest"]["degree"]) == (
        PUBLISHED["v2_degree"], PUBLISHED["v2_line_multiplicity"], PUBLISHED["v2_rest_degree"])
    q0, q1, q2, q3, h = sympy.symbols("q0 q1 q2 q3 h")
    s = sympy.sympify(family["shakiness_polynomial"], locals={"h": h})
    printed = sympy.sympify(PUBLISHED["shakiness"])
    assert sympy.expand(s.subs(h, 3) + 512 * printed) == 0


@pytest.mark.parametrize("extra, field", [("pose = [1, 0, 0, 0]\n", "pose"),
                                          ("[expect_hierarchy]\nv2_degree = 18\n", "expect_hierarchy")])
def test_a_parametric_design_has_no_pose(run_cli, write_toml, extra, field):
    code, out, err = run_cli("rpr", "hierarchy", write_toml(FAMILY + extra))
    assert code == 2 and out == "" and f": {field}: a design with symbolic parameters" in err


@pytest.mark.parametrize("value, problem", [('"sqrt(2)*h"', "sqrt together with symbolic"),
                                            ('"k + 1"', "unknown symbol 'k'"),
                                            ('"1/h"', "division by an expression")])
def test_bad_parametric_coordinates(run_cli, write_toml, value, problem):
    code, _, err = run_cli("rpr", "hierarchy", write_toml(FAMILY.replace('["h", 0]', f"[{value}, 0]")))
    assert code == 2 and "base[1][0]" in err and problem in err and err.count("\n") == 1


@pytest.mark.parametrize("args", [["order", "FILE"], ["order", "FILE", "--model", "bar-joint"],
                                  ["rpr", "bar-joint", "FILE"]])
def test_a_parametric_design_has_no_flexion_order(run_cli, write_toml, args):
    path = write_toml(FAMILY)
    code, _, err = run_cli(*(path if a == "FILE" else a for a in args))
    assert code == 2 and ": parameters: " in err and "needs numbers" in err


def test_refined_interval_keeps_a_root_between_two_rational_roots():
    # (u^2 - 2)(u - 1)(u - 2): sympy isolates sqrt(2) in the open interval (1, 2), whose ends
    # are the other two roots; the refinement must find sqrt(2), not an end
    import sympy

    from pipeline.shakiness.hierarchy import refined_interval

    u = sympy.Symbol("u")
    g = sympy.Poly((u ** 2 - 2) * (u - 1) * (u - 2), u)
    coeffs = [Fraction(int(c)) for c in reversed(g.all_coeffs())]
    found = []
    for (lo, hi), _ in g.intervals():
        a, b = refined_interval(coeffs, Fraction(int(lo.p), int(lo.q)),
                                Fraction(int(hi.p), int(hi.q)), Fraction(1, 10 ** 12))
        assert b - a <= Fraction(1, 10 ** 12)
        found.append((a + b) / 2)
    assert sorted(float(x) for x in found) == pytest.approx([-2 ** 0.5, 1, 2 ** 0.5, 2],
                                                            abs=1e-11)


@needs_singular
def test_finite_part_counts_a_double_point_once(tmp_path):
    # hand-derived: q3 = 0, (q2 - 1)^2 (q2 - 2) = 0, q0 (q2 - 1) = 0, q0^2 = q0 in the chart
    # q1 = 1 has the points (0,1,1,0) (double), (0,1,2,0) and (1,1,1,0): length 4, 3 distinct,
    # 3 real; the eliminant on the ideal is not squarefree, so this is the zeroRad path.  The
    # three points (0:1:1:0), (1:1:2:0), (-1:1:3:0) of the library's example: 3, 3, 3.
    import subprocess

    from pipeline.backends.runner import scripts_dir

    script = tmp_path / "fp.sing"
    script.write_text(f'LIB "{scripts_dir() / "flexion_rpr.lib"}";\n'
                      "ring r = 0,(q0,q1,q2,q3),dp;\n"
                      "ideal I2 = q3, (q2 - q1)^2*(q2 - 2*q1), q0*(q2 - q1), q0^2 - q0*q1;\n"
                      "list L = finitePart(I2, 1); print(string(L[2]) + \" \" + string(L[3])"
                      " + \" \" + string(L[10]));\n"
                      "ideal I = q3, 2*q1*q2 - 2*q1^2 + q0*q1 - 3*q0^2, q0^3 - q0*q1^2;\n"
                      "L = finitePart(I, 1); print(string(L[2]) + \" \" + string(L[3])"
                      " + \" \" + string(L[10]));\nquit;\n")
    out = subprocess.run(["Singular", "-q", str(script)], capture_output=True, text=True,
                         timeout=120).stdout.split("\n")
    assert out[:2] == ["4 3 3", "3 3 3"]
