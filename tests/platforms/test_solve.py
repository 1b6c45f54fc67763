"""flexion sg solve: the direct kinematics of Stewart–Gough platforms against published counts
(msolve over Q)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pipeline.analyses.models import from_dict, load
from pipeline.analyses.protocol import run
from pipeline.analyses.sg_solve import SG_SOLVE, SolveOptions
from pipeline.io.values import read_toml
from tests.conftest import REPO, validate_json

PLATFORMS = REPO / "data" / "platforms"


def _solve(model, cross_check=False):
    return run(SG_SOLVE, model, SolveOptions(cross_check=cross_check, timeout=120))


def test_dietmaiers_design_has_40_real_realizations_at_six_decimals():
    # Dietmaier 1998: 40 real postures; the file holds the six-decimal rounding its source
    # prints, and all 40 stay real there.  The source also prints one of them (rotation and
    # translation, rounded): it must be among ours
    res = _solve(load(PLATFORMS / "dietmaier_40_real.toml"))
    assert (res.outcome, res.complex_count, res.real_count) == ("ok", 40, 40)
    assert max(p.leg_residual for p in res.poses) < 1e-9
    t_published = np.array([0.955868038233880, -0.046995628998516, -0.290013283037649])
    R_published = np.array([[-0.040450357031281, -0.932229494397471, 0.359599691867884],
                            [0.983337493748685, 0.026695523074364, 0.179818582009314],
                            [-0.177231887661606, 0.360881585597300, 0.915616371179918]])
    close = [p for p in res.poses
             if np.allclose(p.translation, t_published, atol=1e-5)
             and np.allclose(p.rotation, R_published, atol=1e-5)]
    assert len(close) == 1


def test_the_octahedral_platform_has_16_realizations_in_mirrored_pairs():
    # Nanua, Waldron and Murthy 1990: 16 over C, mirrored in pairs in the base plane (z -> -z
    # for a planar base and platform), so the real ones come in pairs; the file's pose is one
    res = _solve(load(PLATFORMS / "octahedral_generic_pose.toml"), cross_check=True)
    assert (res.outcome, res.complex_count) == ("ok", 16)
    # phcpy, an independent numerical method, finds the same counts
    assert res.agree is True and (res.numeric_count, res.numeric_real) == (16, res.real_count)
    assert res.real_count % 2 == 0 and res.real_count == len(res.poses)
    translations = sorted(tuple(round(x, 9) for x in p.translation) for p in res.poses)
    assert (1.0, 1.0, 2.0) in translations and (1.0, 1.0, -2.0) in translations
    for p in res.poses:   # each pose's mirror image is a pose too
        x, y, z = p.translation
        assert any(np.allclose(q.translation, (x, y, -z), atol=1e-9) for q in res.poses)


def test_a_generic_integer_design_has_40_complex_realizations():
    # a general 6-6 platform has 40 realizations over C (Raghavan 1993; Husty 1996)
    design = from_dict({"name": "generic integer design",
                        "base": [[0, 0, 0], [5, 1, -2], [1, 6, 3], [-4, 2, 1], [2, -3, 5],
                                 [-1, -5, -3]],
                        "platform": [[1, 2, 0], [-2, 1, 1], [0, -3, 2], [3, 1, -1], [-1, 0, -2],
                                     [2, 2, 3]],
                        "quaternion": [2, 1, -1, 3], "translation": [1, -2, 4]})
    res = _solve(design)
    assert (res.outcome, res.complex_count) == ("ok", 40)
    # at least the file's pose is real; the non-real ones come in conjugate pairs
    assert 1 <= res.real_count <= 40 and res.real_count % 2 == 0
    assert max(p.leg_residual for p in res.poses) < 1e-9


def test_sg_solve_json_validates_and_a_wrong_file_kind_is_exit_2(run_cli):
    code, out, _ = run_cli("sg", "solve", PLATFORMS / "octahedral_generic_pose.toml", "--json",
                           "--no-check")
    obj = json.loads(out)
    validate_json(obj, "sg-solve")
    assert code == 0 and obj["complex_count"] == 16
    code, out, err = run_cli("sg", "solve", REPO / "data" / "manipulators" / "seed001_design.toml")
    assert code == 2 and out == "" and "flexion sg solve needs a Stewart" in err, err


def _raw_with_counts(numeric_solutions: int):
    """A recorded-style raw output: msolve's answer for two real points (x, y) = (+-1, 0)
    of x^2 = 1, y = 0, and a phcpy run that found ``numeric_solutions`` of them."""
    msolve_text = ("[0, [0, 2, 2, ['x', 'y'], [1, 0], [1, []]], [1, [[[-1, -1], [0, 0]], "
                   "[[1, 1], [0, 0]]]]]:")
    finite = [[[1.0, 0.0], [0.0, 0.0]], [[-1.0, 0.0], [0.0, 0.0]], [[3.0, 0.0], [0.0, 0.0]]]
    return {"file": "t.toml", "name": "t", "names": ["x", "y"], "chart": [1, 0, 0, 0],
            "base": [], "platform": [], "legs2": [], "msolve": msolve_text, "version": "m",
            "seconds": 0.1,
            "phc": {"version": "p", "polys": [[[[2, 0], 1], [[0, 0], -1]], [[[0, 1], 1]]],
                    "runs": [{"seed": 1, "seconds": 0.1, "paths": 2,
                              "kinds": {"finite": 2, "infinity": 0, "failed": 0},
                              "finite": finite[:numeric_solutions]}]}}


def test_the_judge_shows_a_contradicting_numerical_count_as_a_disagreement(monkeypatch):
    # the judge on hand-made raw outputs: the same counts agree, fewer are an incomplete
    # cross-check, and a solution msolve does not have (here x = 3 is none: it fails the
    # residual test, so it is not counted) cannot make the counts exceed
    from pipeline.analyses import sg_solve

    monkeypatch.setattr(sg_solve, "real_pose", lambda *a: None)
    agree = sg_solve.direct_kinematics(_raw_with_counts(2))
    assert (agree.complex_count, agree.real_count, agree.agree, agree.outcome) == (2, 2, True, "ok")
    fewer = sg_solve.direct_kinematics(_raw_with_counts(1))
    assert fewer.agree is None and fewer.outcome == "ok"
    assert any("incomplete" in e for e in fewer.evidence)
    raw = _raw_with_counts(2)
    raw["msolve"] = raw["msolve"].replace("[[1, 1], [0, 0]]", "[[1, 1], [5, 5]]").replace(
        ", 2, 2,", ", 2, 3,")    # msolve claims 3 complex, one real point fewer on y = 0
    raw["msolve"] = raw["msolve"].replace("[[-1, -1], [0, 0]], ", "")
    odd = sg_solve.direct_kinematics(raw)
    assert (odd.complex_count, odd.real_count) == (3, 1)
    assert odd.agree is False and odd.outcome == "disagree"
    assert any("DISAGREES" in e for e in odd.evidence)


@pytest.mark.slow
def test_phcpy_finds_dietmaiers_40_real_realizations_too():
    # the numerical cross-check on the hardest file: one seed loses some paths, the second
    # gamma finds the rest (about 30 s)
    res = _solve(load(PLATFORMS / "dietmaier_40_real.toml"), cross_check=True)
    assert res.agree is True and (res.numeric_count, res.numeric_real) == (40, 40)


def test_the_regression_compares_published_counts_and_refuses_bad_expectations(tmp_path):
    from pipeline.errors import DefinitionError
    from pipeline.platforms.kinematics import DirectKinematics
    from pipeline.reports.platform_regression import _expected, platform_checks

    res = DirectKinematics("f", "n", "ok", complex_count=40, real_count=38, agree=None)
    checks = platform_checks(res, {"complex": 40, "real": 40, "source": "s"})
    assert [(c.what, c.ok) for c in checks] == [("complex realizations", True),
                                                ("real realizations", False),
                                                ("cross-check", None)]
    path = tmp_path / "p.toml"
    for body, field in (('[expect_solve]\ncomplex = 40\n', "expect_solve.source"),
                        ('[expect_solve]\ncomplex = "40"\nsource = "x"\n', "expect_solve.complex"),
                        ('[expect_solve]\nreal = 4\nsource = "x"\n', "expect_solve.complex"),
                        ('[expect_solve]\ncomplex = 4\nsource = "x"\nother = 1\n',
                         "expect_solve.other")):
        path.write_text(body)
        with pytest.raises(DefinitionError) as info:
            _expected(path)
        assert info.value.field == field


def test_every_realization_of_dietmaiers_design_is_simple():
    # 40 distinct: a design has at most 40 counted with multiplicity (parameter continuation),
    # so all are simple; msolve's count with multiplicity over Q and over two primes says 40
    res = _solve(load(PLATFORMS / "dietmaier_40_real.toml"))
    assert (res.complex_count, res.with_multiplicity, res.all_simple) == (40, 40, True)
    assert res.modular_dimensions == [40, 40]
    assert any("parameter continuation" in e for e in res.evidence)


def test_the_constructed_double_realization_is_counted_once_and_shown_multiple():
    # data/platforms/legs_meeting_an_axis.toml: its pose is a fold (multiplicity 2, derived in
    # tests/platforms/test_singularity.py), so the distinct realizations are fewer than the
    # count with multiplicity, which is at most the generic 40
    res = _solve(load(PLATFORMS / "legs_meeting_an_axis.toml"))
    assert res.all_simple is False and res.outcome == "ok"
    assert res.with_multiplicity - res.complex_count >= 1 and res.with_multiplicity <= 40
    assert res.modular_dimensions == [res.with_multiplicity] * 2
    assert "with multiplicity" in res.message


def test_the_count_and_msolves_header_contradicting_is_a_disagreement(monkeypatch):
    # a hand-made answer: 2 distinct solutions, 3 with multiplicity; with a generic number of
    # 2 the count would prove both simple: the two must be shown contradicting
    from pipeline.analyses import sg_solve

    monkeypatch.setattr(sg_solve, "real_pose", lambda *a: None)
    raw = _raw_with_counts(2)
    raw["msolve"] = ("[0, [0, 2, 3, ['x', 'y'], [1, 0], [1, [[1, [-1, 0, 1]], [1, [0, 2]], "
                     "[[0, [0]], 1]]]], [1, [[[-1, -1], [0, 0]], [[1, 1], [0, 0]]]]]:")
    res = sg_solve.direct_kinematics(raw)
    assert (res.complex_count, res.with_multiplicity, res.all_simple) == (2, 3, False)
    assert res.outcome == "ok"
    monkeypatch.setattr(sg_solve, "GENERIC_COUNT", 2)
    res = sg_solve.direct_kinematics(raw)
    assert res.outcome == "disagree" and any(e.startswith("DISAGREE") for e in res.evidence)


def test_the_counts_are_certified_complete_off_the_charts_hyperplane():
    # no realization of the three designs lies on 3 e0 + 5 e1 + 7 e2 + 11 e3 = 0 (msolve: no
    # solution on the hyperplane's three parts); the counts above are then all realizations
    for name in ("dietmaier_40_real", "octahedral_generic_pose", "legs_meeting_an_axis"):
        res = _solve(load(PLATFORMS / f"{name}.toml"))
        assert res.chart_complete is True, name
        assert any(e.startswith("complete: no realization lies on") for e in res.evidence)


def test_a_pose_on_the_charts_hyperplane_is_reported_not_counted():
    # the octahedral design at a pose with e = (5, -3, 0, 0): 3*5 + 5*(-3) = 0, so the chart
    # 3 e0 + 5 e1 + 7 e2 + 11 e3 = 1 cannot see it; the answer must say the count is incomplete
    data = read_toml(PLATFORMS / "octahedral_generic_pose.toml")
    for key in ("legs", "expect", "expect_solve"):
        data.pop(key, None)
    res = _solve(from_dict(dict(data, quaternion=[5, -3, 0, 0])))
    assert res.chart_complete is False and res.status == "incomplete"
    assert res.outcome == "undecided" and "not counted" in res.message


def test_a_design_over_a_number_field_has_the_counts_of_its_rational_approximation():
    # a general 6-6 design with one coordinate sqrt(2): 40 over C (Raghavan 1993; Husty 1996);
    # its real count must be that of the same design with sqrt(2) rounded to 20 digits (no
    # two realizations are near each other: both are counted exactly), and phcpy agrees
    design = {"name": "generic design over Q(sqrt 2)",
              "base": [[0, 0, 0], [5, 1, "sqrt(2)"], [1, 6, 3], [-4, 2, 1], [2, -3, 5],
                       [-1, -5, -3]],
              "platform": [[1, 2, 0], [-2, 1, 1], [0, -3, 2], [3, 1, -1], [-1, 0, -2],
                           [2, 2, 3]],
              "quaternion": [2, 1, -1, 3], "translation": [1, -2, 4]}
    res = _solve(from_dict(design), cross_check=True)
    rounded = dict(design, base=[[0, 0, 0], [5, 1, "1.4142135623730950488"]] + design["base"][2:])
    approx = _solve(from_dict(rounded))
    assert (res.outcome, res.complex_count, res.all_simple) == ("ok", 40, True)
    assert res.real_count == approx.real_count >= 1      # the file's pose is real
    assert res.agree is True and (res.numeric_count, res.numeric_real) == (40, res.real_count)
    assert any("conjugate designs" in e for e in res.evidence)
