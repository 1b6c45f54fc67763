"""``flexion draw``: the picture holds what the framework has.  Expected counts come from the
frameworks themselves: the flat triangle has one nontrivial flex (the middle point moves off
the line: 6 coordinates - 3 trivial motions - rank 2), the cube 24 - 6 - 12 = 6 (12 independent
bars), the guided cusp point one (R(X) has rank 1 on 2 coordinates)."""

from __future__ import annotations

import json

from tests.conftest import REPO, needs_phcpy, needs_singular, validate_json

FRAMEWORKS = REPO / "data" / "frameworks"


def test_flat_triangle_svg_has_its_labels_and_flex(tmp_path, run_cli):
    out = tmp_path / "flat.svg"
    code, stdout, _ = run_cli("draw", FRAMEWORKS / "flat_triangle.toml", "-o", out, "--json")
    assert code == 0
    info = json.loads(stdout)
    validate_json(info, "draw")
    assert (info["flexes"], info["flexes_drawn"], info["bars"]) == (1, 1, 3)
    svg = out.read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    for label in (">A<", ">B<", ">C<", "infinitesimal flex 1"):
        assert label in svg


def test_cube_in_space_and_guided_point(tmp_path, run_cli):
    out = tmp_path / "cube.png"
    code, stdout, _ = run_cli("draw", FRAMEWORKS / "pyrigi" / "cube.toml", "-o", out, "--json")
    assert code == 0
    info = json.loads(stdout)
    assert info["dimension"] == 3 and info["flexes"] == 6 and info["flexes_drawn"] == 2
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, stdout, _ = run_cli("draw", FRAMEWORKS / "guided_point_cusp.toml", "-o",
                              tmp_path / "cusp.pdf", "--json")
    info = json.loads(stdout)
    assert code == 0 and info["flexes"] == 1 and info["pinned"] == ["A", "B"]
    assert info["guidance_curves"] == ["y_P + x_P*y_P - x_P^2/2 - x_P^3"]


def test_bad_output_or_input(tmp_path, run_cli):
    code, _, err = run_cli("draw", FRAMEWORKS / "flat_triangle.toml", "-o", tmp_path / "x.gif")
    assert code == 2 and "--output" in err and ".svg" in err
    code, _, err = run_cli("draw", REPO / "data" / "linkages" / "planar_4bar.toml",
                           "-o", tmp_path / "x.svg")
    assert code == 2 and "needs a framework file" in err and err.count("\n") == 1
    code, _, err = run_cli("draw", REPO / "data" / "manipulators" / "seed001_design.toml",
                           "--levels", "0")
    assert code == 2 and "--levels" in err


@needs_singular
def test_the_real_poses_of_the_seeds_design(tmp_path, run_cli):
    # seed 001: V_3 of this design has 10 real points (data/manipulators/seed001_design.toml)
    out = tmp_path / "poses.svg"
    code, stdout, _ = run_cli("draw", REPO / "data" / "manipulators" / "seed001_design.toml",
                              "-o", out, "--json")
    assert code == 0
    info = json.loads(stdout)
    validate_json(info, "draw")
    assert (info["poses"], info["level"], info["note"]) == (10, 3, "")
    svg = out.read_text()
    assert svg.count("V_3 pose ") == 10 and svg.count(">M1<") == 10
    code, stdout, _ = run_cli("draw", REPO / "data" / "manipulators" / "seed001_design.toml",
                              "-o", tmp_path / "v2.png", "--levels", "2")
    assert code == 0 and "the design only" in stdout and "no finite level" in stdout


@needs_phcpy
def test_plot_of_the_numeric_evidence(tmp_path, run_cli):
    # the flat triangle is 2-rigid (seed 001): its cluster has 2 solutions, whose distance to
    # X shrinks like eps^(1/2) (on the whole system: the peel would leave one bar)
    out = tmp_path / "numeric.png"
    flat = FRAMEWORKS / "flat_triangle.toml"
    code, stdout, _ = run_cli("order", flat, "--method", "numeric", "--plot", out, "--json",
                              "--no-peel")
    assert code == 0 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    obj = json.loads(stdout)
    validate_json(obj, "order")
    data = obj["methods"]["numeric"]["perturbation"]
    assert {r["count"] for r in data["runs"]} == {2} and len(data["runs"]) == 6
    assert all(abs(p - 0.5) < 0.1 for p in data["exponents"].values())
    for args, problem in (((flat, flat, "--method", "numeric"), "one FILE"),
                          ((flat,), "--method numeric"),
                          ((flat, "--method", "numeric"), "suffix")):
        target = tmp_path / ("x.gif" if problem == "suffix" else "x.png")
        code, _, err = run_cli("order", *args, "--plot", target)
        assert code == 2 and problem in err and err.count("\n") == 1


def test_a_platforms_singularity_surface_is_drawn_through_its_pose(run_cli, tmp_path):
    # the constructed singular pose (its legs meet the z-axis: data file) and a regular one
    platforms = REPO / "data" / "platforms"
    for name, state in (("legs_meeting_an_axis", "singular"), ("octahedral_generic_pose",
                                                                "regular")):
        out = tmp_path / f"{name}.png"
        code, text, _ = run_cli("draw", platforms / f"{name}.toml", "-o", out, "--json")
        obj = json.loads(text)
        validate_json(obj, "draw")
        assert code == 0 and obj["subject"] == "platform" and out.read_bytes()[:4] == b"\x89PNG"
        assert obj["note"].endswith(f"the pose is {state}") and "degree 3" in obj["note"]
    code, text, err = run_cli("draw", platforms / "dietmaier_40_real.toml", "-o",
                              tmp_path / "d.png")
    assert code == 2 and "quaternion: missing" in err
