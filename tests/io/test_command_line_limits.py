"""Command-line numbers are checked before any work: a time limit is a finite number of
seconds up to a week, a cone order is an integer from 1 to 20, a dimension is the integer 2
or 3.  Each problem is one line on stderr and exit status 2."""

from __future__ import annotations

import pytest

from tests.conftest import DATA, REPO

FOURBAR = REPO / "data" / "linkages" / "planar_4bar.toml"


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1e300", "0", "-5"])
@pytest.mark.parametrize("command, path", [("order", DATA / "triangle.toml"),
                                           ("linkage", FOURBAR)])
def test_time_limit_must_be_a_real_limit(run_cli, command, path, value):
    code, out, err = run_cli(command, path, f"--timeout={value}")
    assert code == 2 and out == ""
    assert err.startswith("flexion: --timeout: must be a number of seconds above 0")
    assert err.count("\n") == 1


@pytest.mark.parametrize("value", ["0", "-1", "21", "1000000"])
def test_cone_order_is_bounded(run_cli, value):
    code, out, err = run_cli("linkage", FOURBAR, f"--order={value}")
    assert code == 2 and out == "" and err.startswith("flexion: --order: must be an integer")


@pytest.mark.parametrize("value", ["2.0", "3.0", "true", '"2"', "4"])
def test_dimension_is_the_integer_2_or_3(run_cli, write_toml, value):
    path = write_toml(f'name = "t"\ndimension = {value}\nbars = [["A", "B"]]\n'
                      '[points]\nA = [0, 0]\nB = [1, 0]\n')
    code, out, err = run_cli("order", path)
    assert code == 2 and "dimension: must be 2 or 3" in err and err.count("\n") == 1


def test_the_api_checks_the_same_limits():
    import pipeline

    with pytest.raises(ValueError, match="timeout: must be"):
        pipeline.flexion_order(DATA / "triangle.toml", timeout=float("inf"))
    with pytest.raises(ValueError, match="order: must be an integer from 1 to 20"):
        pipeline.kinematic_analysis(FOURBAR, order=50)
