"""Linkages (seed 000): the reduced computation of the cones against the direct one (the
definition), the mobility count, singularities of hand-made linkages, symbolic parameters,
and bad input.  The published values of the data files: tests/analyses/test_linkage_judge.py
(recorded) and the slow set (live)."""

from __future__ import annotations

import json

import pytest

from pipeline.io.linkage_file import load_linkage
from pipeline.kinematics.cones import linkage_analysis
from pipeline.linkages.screws import bracket, lie_closure_dimension, mobility_counts
from tests.conftest import REPO, needs_singular

LINKAGES = REPO / "data" / "linkages"
FILES = sorted(p.name for p in LINKAGES.glob("*.toml"))


# The published values of every reference file are checked on the recorded transcripts
# (tests/analyses/test_linkage_judge.py, in milliseconds) and live in the slow set
# (tests/analyses/test_recordings_live.py) and the main job.


NUMERIC_FILES = [f for f in FILES if not load_linkage(LINKAGES / f).parameters]


@needs_singular
@pytest.mark.parametrize("name", NUMERIC_FILES)
def test_reduced_computation_agrees_with_the_definition(name):
    # "direct": eliminate every higher jet of the series (the definition of K^k, L1556);
    # "reduced": solve for the jets with the constant Jacobian. Same cones, order by order.
    lk = load_linkage(LINKAGES / name)
    a = linkage_analysis(lk, 3, 120, method="direct")
    b = linkage_analysis(lk, 3, 120, method="reduced")
    assert a.status == b.status == "ok"
    assert [(c.order, c.real_dimension, c.complex_dimension) for c in a.cones] == \
           [(c.order, c.real_dimension, c.complex_dimension) for c in b.cones]
    for ca, cb in zip(a.cones, b.cones):
        assert sorted(sorted(c.equations) for c in ca.components) == \
               sorted(sorted(c.equations) for c in cb.components)


def test_mobility_count_and_lie_closure():
    # Grubler for a planar 4-bar: 3(b - 1) - 2n = 3*3 - 2*4 = 1; planar screws span a
    # 3-dimensional subalgebra of se(3) (rotations about z and translations in the plane)
    lk = load_linkage(LINKAGES / "planar_4bar.toml")
    assert mobility_counts(lk) == {"motion_space_dimension": 3, "count": 1, "spatial_count": -2}
    sph = load_linkage(LINKAGES / "spherical_4bar_pathological.toml")
    assert lie_closure_dimension(sph) == 3  # so(3)
    # the screw product of two rotations about parallel z-axes is a translation
    y1, y2 = lk.screws[1], lk.screws[3]
    assert [c.constant_value() for c in bracket(y1, y2, lk)][:3] == [0, 0, 0]


@needs_singular
def test_linkage_json_keys(run_cli):
    code, out, _ = run_cli("linkage", LINKAGES / "planar_4bar.toml", "--json")
    assert code == 0
    obj = json.loads(out)
    for key in ("delta_diff", "delta_loc", "kappa", "shaky_order", "cones", "mobility_ckg",
                "c_space_singularity", "kinematic_singularity", "underconstrained", "rank_J"):
        assert key in obj
    assert obj["cones"][0]["components"][0]["real_dimension_by"] == "linear over the reals"
    # K^2 = K^3 = K^4 is not a proof that the cones stop shrinking: the statements are
    # undecided with a reason, and if_stable holds them as assumed (not proven) verdicts
    assert obj["kappa_proven"] is False
    assert obj["kinematic_singularity"] == {"value": None, "proven": False, "reason": (
        "not decided: C^K V is only known to lie in K^4 (= K^2); see if_stable")}
    assert obj["if_stable"]["c_space_singularity"]["value"] is True
    assert obj["if_stable"]["c_space_singularity"]["proven"] is False


@pytest.mark.parametrize("body,field,problem", [
    ('[[joints]]\nscrew = [0,0,1,0,0,0]\n', "joints[0].between", "two body names"),
    ('[[joints]]\nscrew = [0,0,0,0,0,0]\nbetween = ["A","B"]\n', "joints[0].screw", "zero screw"),
    ('[[joints]]\ntype = "revolute"\naxis = [0,0,1]\nbetween = ["A","B"]\n', "joints[0].point", "3 numbers"),
    ('[[joints]]\ntype = "spherical"\nbetween = ["A","B"]\n', "joints[0].type", "one of"),
    ('[[joints]]\nscrew = [0,0,1,0,0,0]\nbetween = ["A","B"]\ncolour = 1\n', "joints[0].colour", "unknown key"),
    ('[[joints]]\nscrew = [0,0,1,0,0,0.5]\nbetween = ["A","B"]\n', "joints[0].screw[5]", "not exact"),
    ('[[joints]]\nscrew = [0,0,1,0,0,0]\nbetween = ["A","B"]\n[expect]\nsource = "x"\n'
     '[[expect.cones]]\norder = 1\ncomponents = [["y1"]]\n', "expect.cones[0].components[0]", "unknown symbol"),
])
def test_bad_linkage_files(write_toml, run_cli, body, field, problem):
    f = write_toml('name = "bad"\n' + body)
    code, out, err = run_cli("linkage", f)
    assert code == 2 and out == ""
    assert f"{f}: {field}: " in err and problem in err


def test_disconnected_linkage_is_rejected(write_toml, run_cli):
    f = write_toml('name = "two pieces"\n[[joints]]\nscrew = [0,0,1,0,0,0]\nbetween = ["A","B"]\n'
                   '[[joints]]\nscrew = [0,0,1,0,1,0]\nbetween = ["C","D"]\n')
    code, _, err = run_cli("linkage", f)
    assert code == 2 and "connected" in err


@needs_singular
@pytest.mark.parametrize("name", ["planar_4bar.toml", "planar_5bar.toml"])
def test_flexion_order_of_a_moving_linkage_is_infinite(name, run_cli):
    # both move (seed 000: delta_loc = 1 and 2), so V is positive-dimensional at q
    code, out, _ = run_cli("order", LINKAGES / name, "--method", "global", "--json")
    assert code == 0
    assert json.loads(out)["flexion_order"] == "inf"


def planar_linkage(name: str, joints: list[tuple], kinematics: str = "") -> str:
    """A linkage file with joints (point, body, body): a revolute joint about the z-parallel
    axis through the point, or ("slide x", body, body) for a prismatic joint along x."""
    parts = [f'name = "{name}"\n', kinematics]
    for point, a, b in joints:
        if point == "slide x":
            parts.append(f'[[joints]]\ntype = "prismatic"\naxis = [1, 0, 0]\nbetween = ["{a}", "{b}"]\n')
        else:
            parts.append(f'[[joints]]\ntype = "revolute"\naxis = [0, 0, 1]\npoint = [{point[0]}, '
                         f'{point[1]}, 0]\nbetween = ["{a}", "{b}"]\n')
    return "".join(parts)


TRIANGLE_LOOP = planar_linkage("three revolute joints in a loop at the corners of a triangle",
                               [((0, 0), "C", "A"), ((4, 0), "A", "B"), ((1, 3), "B", "C")])


@needs_singular
def test_flexion_order_of_a_rigid_linkage(write_toml, run_cli):
    # three bars joined in a triangle: the three planar screws at non-collinear points are
    # independent (rank J = 3 = n), so q = 0 is a simple isolated point: multiplicity 1
    f = write_toml(TRIANGLE_LOOP)
    code, out, _ = run_cli("order", f, "--method", "local", "--json")
    assert code == 0
    obj = json.loads(out)
    assert obj["flexion_order"] == 0 and obj["multiplicity"] == 1
    code, out, _ = run_cli("linkage", f, "--json")
    assert json.loads(out)["delta_diff"] == 0


def test_helical_linkage_has_no_polynomial_form(write_toml, run_cli):
    f = write_toml(TRIANGLE_LOOP.replace('type = "revolute"\naxis = [0, 0, 1]\npoint = [0, 0, 0]',
                                         'type = "helical"\naxis = [0, 0, 1]\npoint = [0, 0, 0]\npitch = 1'))
    code, _, err = run_cli("order", f)
    assert code == 2 and "helical" in err and str(f) in err


def _fake(real_dims, same, linear, delta_diff):
    from pipeline.backends.singular import ConeData
    from pipeline.kinematics.results import Cone, LinkageResult

    res = LinkageResult("f", "n", "Q", 4, [["1"]], 2, delta_diff, {})
    res.cones = [Cone(k + 1, [], d, d, []) for k, d in enumerate(real_dims)]
    data = [ConeData(k + 1, (), d, d, (), s, l) for k, (d, s, l) in
            enumerate(zip(real_dims, same, linear))]
    return res, data


def test_kappa_is_not_the_first_repetition():
    from pipeline.kinematics.cones import decide_cone_verdicts

    # seed 000's shaky Assur linkage: K^1 = K^2 = K^3 of dimension 1, K^4 = {0} (L1721-L1725)
    res, data = _fake([1, 1, 1, 0], [False, True, True, False], [True] * 4, 1)
    decide_cone_verdicts(res, data, 4)
    assert (res.kappa, res.kappa_proven, res.delta_loc, res.shaky_order) == (4, True, 0, 3)
    # a repetition up to the last computed order is reported, not taken as proven
    res, data = _fake([2, 1, 1, 1], [False, False, True, True], [True, False, False, False], 2)
    decide_cone_verdicts(res, data, 4)
    assert (res.kappa, res.kappa_proven) == (2, False)
    assert res.c_space_singularity.value is None and res.if_stable["c_space_singularity"].value is True
    # still shrinking at the last order: no answer
    res, data = _fake([3, 2, 1], [False, False, False], [True] * 3, 3)
    decide_cone_verdicts(res, data, 3)
    assert res.status == "not-stabilised" and res.kappa is None


def test_singularity_statements_are_only_the_safe_ones():
    from pipeline.kinematics.cones import singularity_statements

    res, _ = _fake([2, 2], [False, True], [True, True], 2)
    res.delta_loc = 2

    def values(verdicts):
        return tuple(v.value for v in verdicts)

    assert values(singularity_statements(res, True, True)) == (False, False, False)  # smooth
    assert all(v.proven for v in singularity_statements(res, True, True))
    res.delta_loc = 1
    c, k, u = singularity_statements(res, True, True)  # linear but smaller: regular or a cusp times a line
    assert c.value is None and k.reason.startswith("not decided") and u.reason.startswith("not decided")
    assert values(singularity_statements(res, False, True))[:2] == (True, True)  # non-linear: singular
    res.delta_loc = 0
    assert singularity_statements(res, True, True)[0].value is None  # isolated point or cusp


@needs_singular
def test_jet_check_catches_a_wrong_particular_solution(monkeypatch, tmp_path):
    # without the factor i! in reducedJets the jet of order 2 does not solve H^(2) on the
    # double Watt: a copy of the libraries with that bug must fail the internal check
    for lib in (REPO / "m2scripts").iterdir():
        if lib.is_file():
            (tmp_path / lib.name).write_text(lib.read_text())
    lib = tmp_path / "flexion_linkage.lib"
    text = lib.read_text()
    assert text.count("f = f - factorial(i) * Minv") == 1
    lib.write_text(text.replace("f = f - factorial(i) * Minv", "f = f - Minv"))
    monkeypatch.setenv("FLEXION_M2SCRIPTS", str(tmp_path))
    res = linkage_analysis(load_linkage(LINKAGES / "double_watt.toml"), 3, 60)
    assert res.status == "cas-error" and "internal check failed" in res.message


def arm3(y: int) -> str:
    return planar_linkage("planar 3R arm", [((0, 0), "G", "L1"), ((1, 0), "L1", "L2"),
                                            ((2, y), "L2", "L3")], '[kinematics]\noutput = "L3"\n')


@needs_singular
@pytest.mark.parametrize("y,singular_expected", [(0, True), (1, False)])
def test_serial_arm_output_singularity(write_toml, run_cli, y, singular_expected):
    # a planar 3R arm is singular exactly when its three joint points are collinear: the
    # twists (1, p_y, -p_x) of rotations about collinear points span only a plane
    f = write_toml(arm3(y))
    code, out, _ = run_cli("linkage", f, "--json")
    obj = json.loads(out)
    assert code == 0 and obj["delta_diff"] == 3 and obj["delta_loc"] == 3
    assert obj["output_singularity"]["value"] is singular_expected


@needs_singular
@pytest.mark.parametrize("joint,expected", [("1", False), ("2", True)])
def test_four_bar_input_singularity(write_toml, run_cli, joint, expected):
    # at the flat 4-bar the branch V(x1 + x3, x2, x4) turns the bodies between the coincident
    # joints 1 and 3 about that point with joints 2 and 4 at rest: locking joint 2 does not
    # stop the linkage (an input singularity); locking joint 1 stops both branches
    text = (LINKAGES / "planar_4bar.toml").read_text()
    text = text.replace("[[joints]]", f'[kinematics]\ninput = ["{joint}"]\n\n[[joints]]', 1)
    code, out, _ = run_cli("linkage", write_toml(text), "--json")
    obj = json.loads(out)
    assert code == 0 and obj["kappa_proven"] is False  # K^2 = K^3 = K^4
    assert obj["if_stable"]["input_singularity"]["value"] is expected
    assert obj["input_singularity"]["reason"].startswith("not decided")


@pytest.mark.parametrize("table,field,problem", [
    ('[kinematics]\ninput = ["9"]\n', "kinematics.input", "unknown joint"),
    ('[kinematics]\noutput = "Z"\n', "kinematics.output", "unknown body"),
    ('[kinematics]\nspeed = 1\n', "kinematics.speed", "unknown key"),
])
def test_bad_kinematics_table(write_toml, run_cli, table, field, problem):
    f = write_toml('name = "bad"\n' + table +
                   '[[joints]]\nscrew = [0,0,1,0,0,0]\nbetween = ["A","B"]\n')
    code, _, err = run_cli("linkage", f)
    assert code == 2 and f"{f}: {field}: " in err and problem in err


SLIDER_CRANK = planar_linkage(
    "slider-crank at its dead centre",
    [((0, 0), "G", "crank"), ((1, 0), "crank", "rod"), ((3, 0), "rod", "slider"),
     ("slide x", "slider", "G")],
    '[kinematics]\ninput = ["1"]\noutput = "slider"\n')


@needs_singular
def test_slider_crank_dead_centre(write_toml, run_cli):
    # at the dead centre (crank and rod collinear with the slide) the crank turns while the
    # slider is momentarily at rest: an output singularity, not an input one; one DOF
    code, out, _ = run_cli("linkage", write_toml(SLIDER_CRANK), "--json")
    obj = json.loads(out)
    assert code == 0 and obj["delta_diff"] == 1 and obj["delta_loc"] == 1
    # rank J(0) = 3 is the most a planar loop has: V is a smooth curve (constant rank
    # theorem), so C^K V = K^1 is proven and so are the statements decided on it
    assert obj["kappa_proven"] is True and obj["kinematic_singularity"]["value"] is False
    assert obj["output_singularity"]["value"] is True
    assert obj["input_singularity"]["value"] is False


def body_fixed_chain(frames: list[str], screws: list[str]) -> str:
    parts = ['name = "serial chain with body-fixed screws"\n[kinematics]\noutput = "L6"\n']
    for k, (frame, screw) in enumerate(zip(frames, screws)):
        parts.append(f'[[joints]]\nscrew = {screw}\nframe = {frame}\n'
                     f'between = ["{"G" if k == 0 else f"L{k}"}", "L{k + 1}"]\n')
    return "".join(parts)


# the seed's 6R manipulator (seed 000 L977-L996): ^iX_i = (^ie_i, 0), B_i = (I, r_i), with
# numbers for its symbolic lengths: r1 = (0,0,1), r2 = (1,0,0), r3 = (0,1,2), r4 = (0,-1,1),
# r5 = r6 = (0,0,1); axes z, y, y, z, y, z
SIX_R = body_fixed_chain(
    ["{offset = [0,0,1]}", "{offset = [1,0,0]}", "{offset = [0,1,2]}", "{offset = [0,-1,1]}",
     "{offset = [0,0,1]}", "{offset = [0,0,1]}"],
    ["[0,0,1,0,0,0]", "[0,1,0,0,0,0]", "[0,1,0,0,0,0]", "[0,0,1,0,0,0]", "[0,1,0,0,0,0]",
     "[0,0,1,0,0,0]"])


def test_body_fixed_screws_are_moved_to_the_spatial_frame(write_toml):
    # by hand: the axis of joint j passes through A_j = r1 + ... + rj, so Y_j = (e, A_j x e)
    lk = load_linkage(write_toml(SIX_R))
    got = [[c.constant_value() if c.terms else 0 for c in y] for y in lk.screws]
    assert got == [[0, 0, 1, 0, 0, 0], [0, 1, 0, -1, 0, 1], [0, 1, 0, -3, 0, 1],
                   [0, 0, 1, 0, -1, 0], [0, 1, 0, -5, 0, 1], [0, 0, 1, 0, -1, 0]]
    # a rotated frame: B_1 turns by 90 degrees about z, so joint 2's body x-axis is the
    # spatial y-axis; its frame sits at (0,0,1) + R (1,0,0) = (0,1,1)
    rotated = body_fixed_chain(
        ["{offset = [0,0,1], rotation = [[0,-1,0],[1,0,0],[0,0,1]]}", "{offset = [1,0,0]}"],
        ["[0,0,1,0,0,0]", "[1,0,0,0,0,0]"]).replace('output = "L6"', 'output = "L2"')
    lk = load_linkage(write_toml(rotated, "rotated.toml"))
    y2 = [c.constant_value() if c.terms else 0 for c in lk.screws[1]]
    # e = (0,1,0) through (0,1,1): (0,1,1) x (0,1,0) = (-1, 0, 0)
    assert y2 == [0, 1, 0, -1, 0, 0]


@needs_singular
def test_six_r_wrist_singularity(write_toml, run_cli):
    # classical: axes 4 and 6 coincide at q = 0 (both z through (1,0,.)), a wrist singularity
    code, out, _ = run_cli("linkage", write_toml(SIX_R), "--json")
    obj = json.loads(out)
    assert code == 0 and obj["output_singularity"]["value"] is True and obj["cycles"] == []


@pytest.mark.parametrize("frames,between,field,problem", [
    (["{rotation = [[1,0,0],[0,1,0],[0,0,2]]}"], None, "joints[0].frame.rotation", "not a rotation"),
    (["{offset = [0,0,1], spin = 1}"], None, "joints[0].frame.spin", "unknown key"),
    (["{offset = [0,0,1]}", "{offset = [1,0,0]}"], ("L7", "L2"), "joints[1].between", "serial chain"),
])
def test_bad_body_fixed_frames(write_toml, run_cli, frames, between, field, problem):
    text = body_fixed_chain(frames, ["[0,0,1,0,0,0]"] * len(frames))
    if between:
        text = text.replace('between = ["L1", "L2"]', f'between = ["{between[0]}", "{between[1]}"]')
    f = write_toml(text)
    code, out, err = run_cli("linkage", f)
    assert code == 2 and out == ""
    assert f"{f}: {field}: " in err and problem in err


@pytest.mark.parametrize("body,field,problem", [
    ('parameters = ["a"]\n[[joints]]\nscrew = [0,0,1,"c",0,0]\nbetween = ["A","B"]\n',
     "joints[0].screw[3]", "unknown symbol 'c'"),
    ('parameters = ["a"]\n[[joints]]\nscrew = [0,0,1,"1/a",0,0]\nbetween = ["A","B"]\n',
     "joints[0].screw[3]", "division by an expression in the parameters"),
    ('parameters = ["x2"]\n[[joints]]\nscrew = [0,0,1,0,0,0]\nbetween = ["A","B"]\n',
     "parameters[0]", "joint rates"),
    ('parameters = ["a", "a"]\n[[joints]]\nscrew = [0,0,1,0,0,0]\nbetween = ["A","B"]\n',
     "parameters", "twice"),
])
def test_bad_parameters(write_toml, run_cli, body, field, problem):
    f = write_toml('name = "bad"\n' + body)
    code, out, err = run_cli("linkage", f)
    assert code == 2 and out == ""
    assert f"{f}: {field}: " in err and problem in err


def test_flexion_order_refuses_symbolic_parameters(run_cli):
    code, _, err = run_cli("order", LINKAGES / "kong_pfurner_7r.toml")
    assert code == 2 and "symbolic parameters" in err


@needs_singular
def test_symbolic_length_of_a_four_bar(write_toml, run_cli):
    # the seed's folded 4-bar with its lengths L symbolic (Y1 = Y3 = (0,0,1,0,-L,0),
    # Y2 = (0,0,1,0,-2L,0)): the published cones do not depend on L (L1593-L1611)
    body = ('parameters = ["L"]\n' + "".join(
        f'[[joints]]\nscrew = [0,0,1,0,"{v}",0]\nbetween = ["{a}","{b}"]\n'
        for v, a, b in (("-L", "B4", "B1"), ("-2*L", "B1", "B2"), ("-L", "B2", "B3"),
                        ("0", "B3", "B4"))))
    code, out, _ = run_cli("linkage", write_toml('name = "4-bar, length L"\n' + body), "--json",
                           "--order", "3")
    obj = json.loads(out)
    assert code == 0 and obj["parameters"] == ["L"]
    assert obj["delta_diff"] == 2 and obj["if_stable"]["delta_loc"] == 1
    # two lines are not a linear space: a c-space singularity, as for L = 1 (seed L1615)
    assert obj["if_stable"]["c_space_singularity"]["value"] is True
    assert sorted(sorted(c["equations"]) for c in obj["cones"][1]["components"]) == \
        [["x1+x3", "x2", "x4"], ["x1+x4", "x2-x4", "x3+x4"]]


@needs_singular
def test_regress_checks_published_kinematic_values(tmp_path, run_cli):
    # the seed's 4-bar with a wrong published delta_diff (3 instead of 2) and a wrong cone
    text = (LINKAGES / "planar_4bar.toml").read_text()
    wrong = text.replace("delta_diff = 2", "delta_diff = 3").replace(
        'components = [["x1 + x3 + 2*x4", "x2 - x4"]]', 'components = [["x1 + x3", "x2 - x4"]]')
    assert wrong != text
    (tmp_path / "wrong_4bar.toml").write_text(wrong)
    (tmp_path / "right_4bar.toml").write_text(text)
    code, out, _ = run_cli("regress", tmp_path, "--method", "local", "--json", "--report", "")
    obj = json.loads(out)
    rows = {r["file"].split("/")[-1]: r for r in obj["kinematic_rows"]}
    assert code == 1 and not obj["all_ok"]
    assert rows["right_4bar.toml"]["status"] == "ok"
    bad = {c["what"] for c in rows["wrong_4bar.toml"]["checks"] if not c["ok"]}
    assert bad == {"delta_diff", "K^1"}


@needs_singular
def test_parameter_names_never_reach_the_cas(tmp_path):
    # parameters named like the joint rates' letter and like the generated names: the
    # comparison with the published cones must go through generated names only
    from pipeline.reports.kinematic_regression import check_kinematic_file
    body = ('name = "4-bar with lengths x and p"\nparameters = ["x", "p"]\n' + "".join(
        f'[[joints]]\nscrew = [0,0,1,0,"{v}",0]\nbetween = ["{a}","{b}"]\n'
        for v, a, b in (("-x", "B4", "B1"), ("-x - p", "B1", "B2"), ("-x", "B2", "B3"),
                        ("0", "B3", "B4"))))
    # with p = x the seed's 4-bar; for generic x, p the first-order cone is computed by hand:
    # J(0) x = 0 with rows w: x1+x2+x3+x4 = 0, v_y: x*x1 + (x+p)*x2 + x*x3 = 0
    body += ('[expect]\nsource = "by hand: the kernel of J(0)"\n[[expect.cones]]\norder = 1\n'
             'components = [["x1 + x2 + x3 + x4", "x*x1 + (x + p)*x2 + x*x3"]]\n')
    f = tmp_path / "named.toml"
    f.write_text(body)
    row = check_kinematic_file(f)
    assert row.status == "ok", [c.to_json() for c in row.checks]


@needs_singular
def test_seed_six_r_with_symbolic_lengths(write_toml, run_cli):
    # the seed's 6R exactly as printed (L977-L996): ^ie_i = z, y, y, z, y, z, ^ix_i = 0,
    # B_i = (I, r_i) with r1 = (0,0,z1), r2 = (x2,y2,z2), r3 = (0,y3,z3), r4 = (0,-y4,z4),
    # r5 = (0,0,z5), r6 = (0,0,z6), all lengths symbolic.  Axes 4 and 6 both pass through
    # (x2, y2 + y3 - y4) along z for every value of the lengths, so Y4 = Y6: the forward-
    # kinematics Jacobian has rank <= 5 (a wrist singularity), for generic lengths too.
    # (x2 is called u2 here: x1, x2, ... are the joint rates)
    offsets = ['[0, 0, "z1"]', '["u2", "y2", "z2"]', '[0, "y3", "z3"]', '[0, "-y4", "z4"]',
               '[0, 0, "z5"]', '[0, 0, "z6"]']
    axes = ["[0,0,1,0,0,0]", "[0,1,0,0,0,0]", "[0,1,0,0,0,0]", "[0,0,1,0,0,0]",
            "[0,1,0,0,0,0]", "[0,0,1,0,0,0]"]
    text = body_fixed_chain([f"{{offset = {o}}}" for o in offsets], axes)
    text = text.replace('name = "serial chain with body-fixed screws"\n',
                        'name = "the seed\'s 6R"\nparameters = ["z1", "u2", "y2", "z2", "y3", '
                        '"z3", "y4", "z4", "z5", "z6"]\n')
    code, out, _ = run_cli("linkage", write_toml(text), "--json")
    obj = json.loads(out)
    assert code == 0 and obj["output_singularity"]["value"] is True
    lk = load_linkage(write_toml(text, "again.toml"))
    assert lk.screws[3] == lk.screws[5]


@needs_singular
@pytest.mark.parametrize("third,singular_expected", [('"a + b"', True), ('"a + b", "c"', False)])
def test_symbolic_planar_arm(write_toml, run_cli, third, singular_expected):
    # planar 3R arm with joints at (0,0), (a,0) and (a+b, 0) or (a+b, c): collinear joints are
    # an output singularity for all lengths, non-collinear ones for no generic lengths
    point3 = f"[{third}, 0]" if "," not in third else f"[{third}]"
    text = ('name = "3R arm"\nparameters = ["a", "b", "c"]\n[kinematics]\noutput = "L3"\n'
            '[[joints]]\ntype = "revolute"\naxis = [0,0,1]\npoint = [0,0,0]\nbetween = ["G","L1"]\n'
            '[[joints]]\ntype = "revolute"\naxis = [0,0,1]\npoint = ["a",0,0]\nbetween = ["L1","L2"]\n'
            f'[[joints]]\ntype = "revolute"\naxis = [0,0,1]\npoint = {point3.replace("]", ", 0]")}\n'
            'between = ["L2","L3"]\n')
    code, out, _ = run_cli("linkage", write_toml(text), "--json")
    obj = json.loads(out)
    assert code == 0 and obj["output_singularity"]["value"] is singular_expected


@needs_singular
def test_second_order_isolation_only_at_order_two():
    # the spherical 4-bar (K^2 = {0}) is an isolated point, proven, with the seed's statements
    # (L1680-L1684); the double Watt (K^2 != {0}, K^3 = {0}) is a cusp and stays open
    sph = linkage_analysis(load_linkage(LINKAGES / "spherical_4bar_pathological.toml"))
    assert sph.isolated and sph.c_space_singularity.value is False
    assert sph.kinematic_singularity.value is False and sph.underconstrained.value is True
    dw = linkage_analysis(load_linkage(LINKAGES / "double_watt.toml"))
    assert not dw.isolated and dw.c_space_singularity.value is None


def test_parameters_may_take_the_names_shown_for_the_field_generator(write_toml):
    # the generator a of Q(a) is shown under a name that is not a parameter: with parameters
    # alpha, gen and gen_ it becomes gen_0 (it used to run out of names: StopIteration)
    body = ('parameters = ["alpha", "gen", "gen_"]\n' + "".join(
        f'[[joints]]\nscrew = [0,0,1,0,"{v}",0]\nbetween = ["{a}","{b}"]\n'
        for v, a, b in (("-alpha", "B4", "B1"), ("-gen*sqrt(2)", "B1", "B2"), ("-gen_", "B2", "B3"),
                        ("0", "B3", "B4"))))
    lk = load_linkage(write_toml('name = "names"\n' + body))
    assert lk.generator_display() == "gen_0"
    assert lk.field_text() == "Q(gen_0)(alpha, gen, gen_), gen_0 = sqrt(2)"
