"""The classical power-series analysis: (k, n)-flexes against seed 001's published sequences
(the double-Watt mechanisms, cited in each data file's [expect_classical]; judged from
recorded Singular answers, tests/recordings/classical/, the live rerun in the slow set) and
against two cases derived by hand in the tests, live (independent of the jet machinery)."""

from __future__ import annotations

import json

import pytest

from pipeline.api import (
    classical_flexes,
    compare_definitions,
    framework,
    from_dict,
    load,
    polynomial_system,
)
from pipeline.rigidity.classical import largest_order
from tests.conftest import DATA, REPO, needs_singular, validate_json

FILES = sorted(p for p in DATA.glob("*.toml") if "[expect_classical]" in p.read_text())
INF_SEARCH = 6  # for a published "inf": flexible at every order up to here (7 costs 2 minutes)


RECORDINGS = sorted((REPO / "tests" / "recordings" / "classical").glob("*.json"))


def test_there_is_a_recording_of_every_published_sequence():
    assert {json.loads(p.read_text())["file"] for p in RECORDINGS} == \
        {str(p.relative_to(REPO)) for p in FILES}


@pytest.mark.parametrize("path", RECORDINGS, ids=lambda p: p.stem)
def test_stachels_sequence_as_published(path):
    # judged from Singular's recorded answers (scripts/record_raw.py --analysis classical,
    # with the options the published sequence needs); the live run: the slow set
    from pipeline.analyses.classical import CLASSICAL

    rec = json.loads(path.read_text())
    expect = load(REPO / rec["file"]).expect_classical
    res = CLASSICAL.judge(rec["raw"])
    max_order = rec["raw"]["options"]["max_order"]
    assert max_order > max([n for _, n in expect.sequence if n != "inf"] + [INF_SEARCH - 1])
    for k, n in expect.sequence:
        got = res.of(k)
        if n == "inf":
            assert got.at_least and got.largest == max_order, (k, got, expect.source)
        else:
            assert (got.largest, got.at_least) == (n, False), (k, got, expect.source)


@needs_singular
def test_the_cusp_curve_by_hand():
    # y^2 = x^3 at 0.  A jet of leading order k has y_k = 0 (order 2k), so x_k != 0, and the
    # t^(3k) coefficient -x_k^3 + (terms y_i y_j, i + j = 3k) can cancel only if y has a term
    # of order 3k/2: for odd k none exists, so N(k) = 3k - 1; for even k = 2m the jets of
    # (x, y) = (s^2, s^3), s = t^m, never stop: N = inf.  Also seed 001's cusp numbers.
    # ((2, 8) needs a real radical in 10 variables, minutes: k = 2 is searched to 7 only.)
    cusp = from_dict({"name": "cusp y^2 = x^3", "variables": ["x", "y"],
                      "equations": ["y^2 - x^3"], "point": [0, 0]})
    res = classical_flexes(cusp, max_order=7, max_k=2, timeout=300)
    assert (res.of(1).largest, res.of(1).at_least) == (2, False)
    assert (res.of(2).largest, res.of(2).at_least) == (7, True)
    assert res.of(2).irreducible is True  # 7 > 2 (N(1) + 1) - 1 = 5
    assert res.classical == "flexible of order 2, rigid of order 3"
    assert largest_order(polynomial_system(cusp), 3, 9, timeout=300)[:2] == (8, "")


@needs_singular
def test_the_flat_triangle_by_hand():
    # A = (0,0), C = (2,0) pinned, B = (1,0): the ideal is <x - 1, y^2>, so y = y_k t^k + ..
    # gives y^2 = y_k^2 t^(2k): N(k) = 2k - 1, and each such flex is y = s substituted by
    # s = t^k (...): the count cannot prove irreducibility (R(k) = 2k - 1 = N(k))
    flat = framework([(0, 1), (1, 2)], {0: [0, 0], 1: [1, 0], 2: [2, 0]}, pinned=[0, 2])
    res = classical_flexes(flat, max_order=7, max_k=3, timeout=300)
    for k in (1, 2, 3):
        assert (res.of(k).largest, res.of(k).at_least) == (2 * k - 1, False)
    assert res.of(2).irreducible is None and res.of(3).irreducible is None


def test_approximate_input_is_not_applicable(write_toml):
    f = write_toml("""
        name = "approximate"
        dimension = 2
        accuracy = "1e-9"
        pinned = ["A", "C"]
        bars = [["A", "B"], ["B", "C"]]
        [points]
        A = [0, 0]
        B = [1.0, 0.0000000001]
        C = [2, 0]
        """)
    res = classical_flexes(f, max_order=3)
    assert res.status == "not-applicable" and "exact" in res.message


def test_bad_orders_are_refused(run_cli):
    code, _, err = run_cli("classical", "--max-order", "2", "--max-k", "3", DATA / "triangle.toml")
    assert code == 2 and "max-k" in err
    code, _, err = run_cli("compare", "--max-order", "0", DATA / "triangle.toml")
    assert code == 2 and "max-order" in err


@needs_singular
def test_compare_shows_the_cusp_dilemma(run_cli):
    res = compare_definitions(DATA / "double_watt_cusp_free.toml", max_order=6,
                              methods=("local",), timeout=300)
    rows = dict(res.rows)
    assert rows["classical n-th order flex (Stachel's unification)"] == \
        "flexible of order 2, rigid of order 3"
    assert rows["Stachel (k, n)-flexes, N(k) per k"].startswith("(1, 2), (2, >= 6)")
    assert rows["global flexion order (seed 001: multiplicity - 1)"].startswith("infinity")
    assert any("rigid of order 3" in d for d in res.disagreements)
    code, out, _ = run_cli("compare", "--max-order", "6", "--max-k", "2",
                           DATA / "double_watt_guided.toml")
    assert code == 0 and "(1, 2), (2, 5)" in out and "5 (multiplicity 6)" in out
    assert "=> rigid, flexion order 5" in out


@needs_singular
def test_json_of_classical_and_compare_is_valid(run_cli):
    import json

    for command in ("classical", "compare"):
        code, out, err = run_cli(command, "--json", "--max-order", "4", "--max-k", "2",
                                 DATA / "double_watt_guided.toml", DATA / "triangle.toml")
        assert code == 0, err
        for line in out.splitlines():
            obj = json.loads(line)
            validate_json(obj, command)
            if command == "compare":  # the three analyses inside, each by its own schema
                validate_json(obj["classical"], "classical")
                validate_json(obj["order"], "order")
                validate_json(obj["infinitesimal"], "infinitesimal")
