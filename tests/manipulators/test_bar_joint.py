"""The bar-joint model of a 3-RPR manipulator (seed 001, "3-RPR manipulator as bar-joint
framework"): the framework at a pose, the rigidity determinant against the seed's printed
factors, the regions of V1 with the seed's bounds n*, and ``flexion rpr bar-joint``."""

from __future__ import annotations

import json
import random
from fractions import Fraction
from pathlib import Path

import pytest
import sympy

from pipeline.api import bar_joint_model, load
from pipeline.frameworks.system import framework_system
from pipeline.manipulators.bar_joint import platform_in_fixed_frame
from pipeline.manipulators.regions import N_STAR, SEED_FACTORS, bar_joint_region
from tests.conftest import REPO, needs_singular, some_slow, validate_json

REGIONS = sorted((REPO / "data" / "manipulators" / "bar_joint_regions").glob("*.toml"))
FLEXION23 = REPO / "data" / "manipulators" / "flexion23_bar_plate.toml"


def _value(x) -> float:
    return float(Fraction(x.constant_value())) if x.is_constant() else None


@pytest.mark.parametrize("pose", [[1, 0, 0, 0], [3, 4, 1, -2], ["1/2", 1, 0, 5], [0, 2, 1, 1]])
def test_the_platform_points_realize_the_leg_lengths(write_toml, pose):
    # |R m_i + t - M_i|^2 from the fixed-frame positions must be the r_i^2 the bar-plate model
    # computes from the pose by its own formula (homogeneous_constraints)
    path = write_toml(f'name = "d"\nbase = [[0, 0], [3, 0], [1, 3]]\n'
                      f'platform = [[0, 0], [1, 0], [2, 1]]\npose = {json.dumps(pose)}\n')
    man = load(path)
    for (A, B), (x, y), r2 in zip(man.base, platform_in_fixed_frame(man), man.legs2):
        d = man.field.reduce((x - A) * (x - A) + (y - B) * (y - B) - r2)
        assert man.field.is_zero(d)


def test_the_platform_triangle_keeps_its_shape(write_toml):
    path = write_toml('name = "d"\nbase = [[0, 0], [3, 0], [1, 3]]\n'
                      'platform = [[0, 0], [1, 0], [2, 1]]\npose = [3, 4, 1, -2]\n')
    man = load(path)
    fixed = platform_in_fixed_frame(man)
    for i, j in ((0, 1), (1, 2), (0, 2)):
        moving = [(a - c) * (a - c) for a, c in zip(man.platform[i], man.platform[j])]
        now = [(a - c) * (a - c) for a, c in zip(fixed[i], fixed[j])]
        assert man.field.is_zero(moving[0] + moving[1] - now[0] - now[1])


def test_the_flexion23_file_gives_the_hand_written_framework():
    # data/frameworks/rpr_flexion23_bar_joint.toml was written by hand from the same
    # configuration: the generated bar-joint model must give the same system
    generated = framework_system(bar_joint_model(FLEXION23))
    written = framework_system(load(REPO / "data" / "frameworks" / "rpr_flexion23_bar_joint.toml"))
    assert generated.unknown_labels == written.unknown_labels
    assert generated.point == written.point and generated.equations == written.equations
    assert generated.field.minpoly == written.field.minpoly


def test_the_seed_factors_are_the_rigidity_determinant_independently_of_singular():
    # the 8 x 8 matrix of gradients of the squared bar lengths, built here with sympy, at
    # random rational points: det = -256 s1 s2 s3 (each row is twice a rigidity-matrix row,
    # 2^8 = 256; the sign is that of this row and column order)
    A3, B3, a1, b1, a2, b2, a3, b3 = xs = sympy.symbols("A3 B3 a1 b1 a2 b2 a3 b3")
    M = {"M1": (0, 0), "M2": (1, 0), "M3": (A3, B3), "m1": (a1, b1), "m2": (a2, b2),
         "m3": (a3, b3)}
    bars = [("M1", "M3"), ("M2", "M3"), ("m1", "m2"), ("m2", "m3"), ("m1", "m3"),
            ("M1", "m1"), ("M2", "m2"), ("M3", "m3")]
    rows = [[sympy.diff((M[p][0] - M[q][0]) ** 2 + (M[p][1] - M[q][1]) ** 2, x) for x in xs]
            for p, q in bars]
    seed = sympy.Mul(*(sympy.sympify(t, locals={str(x): x for x in xs})
                       for t in SEED_FACTORS.values()))
    rng = random.Random(7)
    for _ in range(5):
        at = {x: sympy.Rational(rng.randint(-9, 9), rng.randint(1, 5)) for x in xs}
        assert sympy.Matrix(rows).subs(at).det() == -256 * seed.subs(at)


@needs_singular
def test_singular_factors_the_determinant_as_the_seed_prints_it():
    from pipeline.shakiness.bar_joint import determinant_check

    check = determinant_check(60)
    assert check.agrees and check.constant == "-256" and check.product_equals_determinant
    assert [f.name for f in check.factors] == ["s1", "s2", "s3"]


def _similar_copy(write_toml, path: Path) -> Path:
    """The configuration moved by z -> (3 + 4i) z + (2 - i): base and platform (identity
    pose, so the platform coordinates are fixed-frame positions) by the same similarity."""
    import tomllib

    data = tomllib.loads(path.read_text())
    move = lambda p: [str(3 * Fraction(p[0]) - 4 * Fraction(p[1]) + 2),  # noqa: E731
                      str(4 * Fraction(p[0]) + 3 * Fraction(p[1]) - 1)]
    base = [move(p) for p in data["base"]]
    platform = [move(p) for p in data["platform"]]
    return write_toml(f'name = "moved"\nbase = {json.dumps(base)}\n'
                      f'platform = {json.dumps(platform)}\npose = [1, 0, 0, 0]\n', "moved.toml")


@pytest.mark.parametrize("path", REGIONS, ids=lambda p: p.stem)
def test_each_region_example_lies_on_its_region(path, write_toml):
    man = load(path)
    region = bar_joint_region(man)
    assert (region.region, region.n_star) in N_STAR.values()
    assert region.n_star == man.expect_bar_joint.multiplicity  # the data file's bound
    moved = bar_joint_region(load(_similar_copy(write_toml, path)))
    assert moved.zero == region.zero  # the normalisation does not change the region


@needs_singular
@pytest.mark.parametrize("path", REGIONS, ids=lambda p: p.stem)
def test_each_region_example_reaches_the_seeds_bound(path):
    # expected: the seed's n* (the data file's [expect_bar_joint]) and the bar-plate value of
    # [expect]; local (exact) and dual (numerical) must both find them, and the product rule
    # 2^f x bar-plate must hold between the two models' systems
    from pipeline.shakiness.bar_joint import bar_joint_configuration

    man = load(path)
    c = bar_joint_configuration(man, ("local", "dual"), 60)
    assert not c.disagreements
    assert c.bar_plate.multiplicity == man.expect.multiplicity and c.bar_plate.agree
    assert c.bar_joint.multiplicity == man.expect_bar_joint.multiplicity and c.bar_joint.agree
    assert c.predicted == c.bar_joint.multiplicity and c.reaches_bound


@needs_singular
def test_the_command_and_its_json(run_cli):
    files = [REGIONS[0], REGIONS[-1]]
    code, out, _ = run_cli("rpr", "bar-joint", *files, "--json")
    assert code == 0
    obj = json.loads(out)
    validate_json(obj, "rpr-bar-joint")
    assert obj["determinant"]["agrees_with_seed"] and len(obj["configurations"]) == 2
    code, out, _ = run_cli("rpr", "bar-joint", files[0])
    assert code == 0 and "agrees with the seed" in out and "reached" in out


@needs_singular
def test_order_with_the_bar_joint_model(run_cli):
    code, out, _ = run_cli("order", REGIONS[0], "--model", "bar-joint", "--json")
    obj = json.loads(out)
    assert code == 0 and obj["kind"] == "manipulator-bar-joint"
    assert obj["multiplicity"] == load(REGIONS[0]).expect_bar_joint.multiplicity


@pytest.mark.parametrize("text, field", [
    ('name = "d"\nbase = [[0, 0], [3, 0], [1, 3]]\nplatform = [[0, 0], [1, 0], [2, 1]]\n', "pose"),
    ('name = "d"\nbase = [[1, 1], [1, 1], [1, 3]]\nplatform = [[0, 0], [1, 0], [2, 1]]\n'
     'pose = [1, 0, 0, 0]\n', "base"),
])
def test_bad_bar_joint_input(run_cli, write_toml, text, field):
    path = write_toml(text)
    for args in (["rpr", "bar-joint", path], ["order", path, "--model", "bar-joint"]):
        code, out, err = run_cli(*args)
        assert code == 2 and out == "" and f": {field}:" in err and err.count("\n") == 1


def test_a_framework_file_has_no_bar_joint_model(run_cli):
    triangle = REPO / "data" / "frameworks" / "triangle.toml"
    for args in (["rpr", "bar-joint", triangle], ["order", triangle, "--model", "bar-joint"]):
        code, _, err = run_cli(*args)
        assert code == 2 and "not a 3-RPR manipulator file" in err


def _truncated_local_length(eqs, xs, n: int) -> int:
    """dim_Q Q[x]/(I + m^n) at x = 0 (sympy Groebner basis, no CAS): the number of monomials
    of degree < n outside the leading monomials."""
    from itertools import product

    mons = [sympy.Mul(*(x ** e for x, e in zip(xs, es)))
            for es in product(range(n + 1), repeat=len(xs)) if sum(es) == n]
    g = sympy.groebner(list(eqs) + mons, *xs, order="grevlex")
    lead = [sympy.Poly(p, *xs).monoms(order="grevlex")[0] for p in g.exprs]
    return sum(1 for es in product(range(n), repeat=len(xs)) if sum(es) < n
               and not any(all(e >= f for e, f in zip(es, le)) for le in lead))


SIX = [p for p in REGIONS if load(p).expect.multiplicity == 6]


# sympy's Groebner bases take 7 to 12 s on these three (some_slow's rule); the others stay
# live, and the recordings and the main job check all seven with the CAS methods
SLOW_SIX = {"s1_s3", "s3_only", "s2_s3"}


@pytest.mark.parametrize("path", some_slow(SIX, SLOW_SIX, key=lambda p: p.stem))
def test_the_bar_plate_multiplicity_6_without_a_cas(path):
    # an independent route to [expect] = 6: the pose (identity in these files) in the chart
    # (t_x, t_y, t = tan(phi/2)) of SE(2), the leg conditions multiplied by n^2 = (1 + t^2)^2,
    # and the length of Q[x]/(I + m^N) for N = 6 and 7: equal lengths mean m^N lies in
    # I + m^(N+1), so m^N lies in I locally (Nakayama), and the length is the multiplicity
    import tomllib

    data = tomllib.loads(path.read_text())
    assert data["rotation"] == [1, 0] and data["position"] == [0, 0]
    tx, ty, t = xs = sympy.symbols("tx ty t")
    c, s, n = 1 - t ** 2, 2 * t, 1 + t ** 2
    eqs = []
    for (A, B), (a, b) in zip(*([[sympy.Rational(str(v)) for v in p] for p in data[k]]
                                for k in ("base", "platform"))):
        x, y = c * a - s * b + tx * n, s * a + c * b + ty * n
        eqs.append(sympy.expand((x - A * n) ** 2 + (y - B * n) ** 2
                                - ((a - A) ** 2 + (b - B) ** 2) * n ** 2))
    assert _truncated_local_length(eqs, xs, 6) == _truncated_local_length(eqs, xs, 7) == 6


def test_the_regression_reports_a_bar_joint_model_it_cannot_build(run_cli, tmp_path):
    # M1 = M2 is a valid bar-plate design but no bar-joint model: an INVALID row, no traceback
    (tmp_path / "m.toml").write_text(
        'name = "d"\nbase = [[1, 1], [1, 1], [1, 3]]\nplatform = [[0, 0], [1, 0], [2, 1]]\n'
        'pose = [1, 0, 0, 0]\n[expect_bar_joint]\nmultiplicity = 1\nsource = "none"\n')
    code, out, _ = run_cli("regress", tmp_path, "--method", "dual", "--report", "", "--json")
    rows = json.loads(out)["rows"]
    assert code == 1 and [r["status"] for r in rows] == ["INVALID"]
    assert rows[0]["model"] == "bar-joint" and "M1 and M2 coincide" in rows[0]["error"]
