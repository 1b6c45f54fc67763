"""The bar-plate model of a 3-RPR manipulator (no CAS)."""

from __future__ import annotations

from fractions import Fraction

import pytest

from pipeline.algebra.field import QQ
from pipeline.algebra.poly import Poly
from pipeline.manipulators.model import Manipulator
from pipeline.manipulators.system import bar_plate_ring, shakiness_polynomial
from tests.conftest import needs_singular


def _point(x, y):
    return (Poly.const(1, x), Poly.const(1, y))


def test_shakiness_polynomial_of_the_seed_design():
    # Seed 001, "3-RPR manipulator as bar-plate framework": base (0,0), (3,0), (1,3), platform
    # (0,0), (1,0), (2,1) give V_1 = {s = 0} with the printed quartic below; our
    # s = det(grad c_1..grad c_4) is -512 times it (the transcript prints it without the
    # constant factor)
    man = Manipulator("seed", "seed 001 design", (_point(0, 0), _point(3, 0), _point(1, 3)),
                      (_point(0, 0), _point(1, 0), _point(2, 1)), QQ)
    ring = bar_plate_ring(man)
    q0, q1, q2, q3 = ring.gens
    published = (5 * q0**3 * q2 - 13 * q0**2 * q1 * q2 - 4 * q0**2 * q1 * q3 + 5 * q0**2 * q2**2
                 + 7 * q0 * q1**2 * q2 + 11 * q0 * q1**2 * q3 - 6 * q0 * q1 * q2**2
                 - 6 * q0 * q1 * q3**2 + 10 * q1**3 * q3 - 5 * q1**2 * q3**2)
    assert shakiness_polynomial(man) == published.scale(Fraction(-512))


def test_a_pose_built_from_geometry_satisfies_the_bar_plate_equations():
    # turn the platform by phi with cos(phi/2) = 3/5, sin(phi/2) = 4/5 (so cos phi = -7/25,
    # sin phi = 24/25 by the double-angle formulas), translate by (1/2, 2), and take as leg
    # lengths the distances |R m_i + t - M_i| computed directly: every c_i vanishes there
    from pipeline.manipulators.system import bar_plate_equations, pose_parameters

    base = [(0, 0), (3, 0), (1, 3)]
    platform = [(0, 0), (1, 0), (2, 1)]
    man = Manipulator("pose", "pose check", tuple(_point(*p) for p in base),
                      tuple(_point(*p) for p in platform), QQ)
    c, s = Fraction(-7, 25), Fraction(24, 25)
    t = (Fraction(1, 2), Fraction(2))
    legs2 = []
    for (A, B), (a, b) in zip(base, platform):
        x, y = c * a - s * b + t[0], s * a + c * b + t[1]
        legs2.append(Poly.const(1, (x - A) ** 2 + (y - B) ** 2))
    q = pose_parameters(*(Poly.const(1, v) for v in (Fraction(3, 5), Fraction(4, 5), *t)))
    ring = bar_plate_ring(man)
    for f in bar_plate_equations(man, legs2):
        assert ring.evaluate(f, list(q)).is_zero()
    # a different translation violates them
    q_wrong = pose_parameters(*(Poly.const(1, v) for v in (Fraction(3, 5), Fraction(4, 5), 1, 2)))
    assert not all(ring.evaluate(f, list(q_wrong)).is_zero() for f in bar_plate_equations(man, legs2))


SEED = ('name = "seed 001 design"\nsource = "seed 001, 3-RPR manipulator as bar-plate framework"\n'
        "base = [[0, 0], [3, 0], [1, 3]]\nplatform = [[0, 0], [1, 0], [2, 1]]\n")


@needs_singular
def test_a_generic_pose_is_a_simple_realization(run_cli, write_toml):
    # s(pose) != 0 means the Jacobian (grad c_1..grad c_4) is invertible there, so the pose
    # is a simple solution (inverse function theorem): multiplicity 1, flexion order 0
    import json

    from pipeline.api import load
    from pipeline.manipulators.system import shakiness_polynomial

    path = write_toml(SEED + 'pose = ["3/5", "4/5", "-1/2", "7/5"]\n')
    man = load(path)
    ring = bar_plate_ring(man)
    assert not ring.evaluate(shakiness_polynomial(man), list(man.pose)).is_zero()
    code, out, _ = run_cli("order", path, "--method", "exact", "--json")
    obj = json.loads(out)
    assert code == 0 and obj["kind"] == "manipulator" and obj["flexion_order"] == 0
    assert obj["unknowns"] == ["q0", "q1", "q2", "q3"]


@needs_singular
def test_a_pose_on_the_shakiness_variety_is_multiple(run_cli, write_toml):
    # (1 : 0 : -1 : 0): with q0 = 1, q1 = 0 the seed's s is 5 q2 (1 + q2), zero at q2 = -1:
    # the Jacobian is singular, so the multiplicity is at least 2; the exact methods agree
    import json

    path = write_toml(SEED + "pose = [1, 0, -1, 0]\n")
    code, out, _ = run_cli("order", path, "--method", "exact", "--json")
    obj = json.loads(out)
    answers = {m: r["multiplicity"] for m, r in obj["methods"].items() if r["status"] == "ok"}
    assert code == 0 and obj["agree"] and answers and min(answers.values()) >= 2


@pytest.mark.parametrize("extra, problem", [
    ("pose = [0, 0, 1, 0]\n", "pose: q0 and q1 are both 0"),
    ("legs = [0, 2, 1]\n", "legs: leg lengths are checked against a pose"),
    ("pose = [1, 0, 0, 0]\nlegs = [0, 2, 1]\n", "legs[2]: is not the length of leg 3"),
    ("pose = [1, 0, 0]\n", "pose: expected a list of 4 entries"),
    ("", "pose: missing: the flexion order is that of a pose"),
])
def test_bad_manipulator_files(run_cli, write_toml, extra, problem):
    code, out, err = run_cli("order", write_toml(SEED + extra))
    assert code == 2 and out == "" and problem in err and err.count("\n") == 1


@needs_singular
@pytest.mark.parametrize("scaled", ["[2, 0, -2, 0]", "[-3, 0, 3, 0]"])
def test_a_projective_pose_has_the_multiplicity_of_its_normalised_representative(
        run_cli, write_toml, scaled):
    # (2 : 0 : -2 : 0) is the pose (1 : 0 : -1 : 0) of the test above: the chart system
    # (C_i with q0 = 1, three unknowns) and the seed's system c_1..c_4 (four unknowns) are
    # different polynomial systems whose local rings at the pose must agree
    import json

    answers = []
    for pose in ("[1, 0, -1, 0]", scaled):
        code, out, _ = run_cli("order", write_toml(SEED + f"pose = {pose}\n"), "--json")
        obj = json.loads(out)
        assert code == 0
        answers.append((obj["multiplicity"], len(obj["unknowns"])))
    assert answers[0][0] == answers[1][0] >= 2
    assert (answers[0][1], answers[1][1]) == (4, 3)


def test_a_pose_given_as_rotation_and_position_is_the_same_projective_point(write_toml):
    # cos phi = -7/25, sin phi = 24/25 (phi/2 has cosine 3/5 and sine 4/5), t = (1/2, 2):
    # the reader's pose must be a multiple of pose_parameters(3/5, 4/5, 1/2, 2), the
    # parameters of the first test, and give the same leg lengths
    from pipeline.api import load
    from pipeline.manipulators.system import pose_parameters

    man = load(write_toml(SEED + 'rotation = ["-7/25", "24/25"]\nposition = ["1/2", 2]\n'))
    ref = pose_parameters(*(Poly.const(1, v) for v in (Fraction(3, 5), Fraction(4, 5),
                                                          Fraction(1, 2), Fraction(2))))
    ratios = {x.constant_value() / y.constant_value() for x, y in zip(man.pose, ref)}
    assert len(ratios) == 1
    other = load(write_toml(SEED + 'pose = ["3/5", "4/5", "-2/5", "19/20"]\n'))
    assert [x.constant_value() for x in man.legs2] == [x.constant_value() for x in other.legs2]


@pytest.mark.parametrize("extra, problem", [
    ('rotation = [1, 0]\n', "position: missing"),
    ('rotation = [1, 1]\nposition = [0, 0]\n', "rotation: [cos phi, sin phi] must satisfy"),
    ('rotation = [1, 0]\nposition = [0, 0]\npose = [1, 0, 0, 0]\n', "rotation: give the pose either"),
])
def test_bad_rotation_and_position(run_cli, write_toml, extra, problem):
    code, out, err = run_cli("order", write_toml(SEED + extra))
    assert code == 2 and problem in err and err.count("\n") == 1
