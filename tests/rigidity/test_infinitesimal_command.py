"""``flexion infinitesimal`` as a user runs it: text and --json (valid against its schema),
exit statuses, bad input, and approximate coordinates with their stated tolerance."""

from __future__ import annotations

import json

from tests.conftest import DATA, REPO, validate_json


def test_json_is_valid_on_every_framework_file(run_cli):
    files = sorted(DATA.glob("*.toml")) + sorted((DATA / "pyrigi").glob("*.toml"))
    code, out, err = run_cli("infinitesimal", "--json", *files)
    assert code == 0, err
    lines = out.splitlines()
    assert len(lines) == len(files)
    for line in lines:
        obj = json.loads(line)
        validate_json(obj, "infinitesimal")
        assert obj["nontrivial_flexes"] == len(obj["flexes"])
        assert obj["rank"] + obj["nontrivial_flexes"] + obj["trivial_flexes"] == len(obj["columns"])
        assert obj["self_stresses"] == len(obj["rows"]) - obj["rank"]


def test_text_names_the_verdict_and_criterion(run_cli):
    code, out, _ = run_cli("infinitesimal", DATA / "pyrigi" / "second_order_rigid.toml")
    assert code == 0
    assert "second-order rigid: yes" in out and "prestress stable: no" in out
    assert "criterion:" in out and "=> second-order rigid (hence rigid), not prestress stable" in out


def test_a_linkage_file_is_refused_with_status_2(run_cli):
    f = REPO / "data" / "linkages" / "double_watt.toml"
    code, out, err = run_cli("infinitesimal", f)
    assert code == 2 and str(f) in err and "framework" in err and out == ""


def test_bad_timeout(run_cli):
    code, _, err = run_cli("infinitesimal", "--timeout", "-1", DATA / "triangle.toml")
    assert code == 2 and "timeout" in err


def test_approximate_coordinates_state_the_tolerance(write_toml, run_cli):
    # the regular octahedron with sqrt(2) to 12 digits: infinitesimally rigid within the
    # tolerance; the unit square moved by 1e-10: one nontrivial flex, no stress
    octa = write_toml("""
        name = "octahedron, 12 digits"
        dimension = 3
        accuracy = "1e-11"
        bars = [["v0", "v2"], ["v0", "v3"], ["v0", "v4"], ["v0", "v5"], ["v1", "v2"], ["v1", "v3"],
                ["v1", "v4"], ["v1", "v5"], ["v2", "v4"], ["v2", "v5"], ["v3", "v4"], ["v3", "v5"]]
        [points]
        v0 = [0, 0, -1.41421356237]
        v1 = [0, 0, 1.41421356237]
        v2 = [-1, -1, 0]
        v3 = [1, 1, 0]
        v4 = [1, -1, 0]
        v5 = [-1, 1, 0]
        """, "octa.toml")
    code, out, err = run_cli("infinitesimal", "--json", octa)
    obj = json.loads(out)
    assert code == 0, err
    assert not obj["exact"] and obj["rank"] == 12 and obj["infinitesimally_rigid"]
    assert 0 < obj["tolerance"] < 1e-9 and "accuracy" in obj["notes"][0]
    square = write_toml("""
        name = "square, moved"
        dimension = 2
        accuracy = "1e-9"
        bars = [["A", "B"], ["B", "C"], ["C", "D"], ["D", "A"]]
        [points]
        A = [0.0000000001, 0]
        B = [1, 0.0000000002]
        C = [1, 1]
        D = [0, 1]
        """, "square.toml")
    code, out, _ = run_cli("infinitesimal", "--json", square)
    obj = json.loads(out)
    assert obj["nontrivial_flexes"] == 1 and obj["self_stresses"] == 0
    assert obj["second_order_rigid"] is False
