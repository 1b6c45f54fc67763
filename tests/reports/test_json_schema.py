"""The --json output of every command, on every reference file, is valid against the JSON
Schema shipped with the package (pipeline/reports/schemas), and order and linkage share the
keys of the same things (schema, kind, file, name, status, field, unknowns)."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from pipeline.reports.json_schema import COMMANDS, json_schema, schema_path
from tests.conftest import DATA, REPO, needs_singular, validate_json

LINKAGE_FILES = sorted((REPO / "data" / "linkages").glob("*.toml")) + \
    sorted((REPO / "data" / "cspaces").glob("*.toml"))
COMMON = {"schema", "kind", "file", "name", "status", "field", "unknowns"}


_validate = validate_json


def test_every_command_has_a_schema_file():
    for c in COMMANDS:
        assert schema_path(c).is_file()
        assert json_schema(c)["properties"]["schema"]["const"] == json_schema(c)["$id"]


def test_the_schema_knows_every_method_status_and_the_order_statuses():
    from typing import get_args

    from pipeline.methods.results import METHOD_STATUSES, OrderStatus

    order = json_schema("order")
    assert set(order["$defs"]["method"]["properties"]["status"]["enum"]) == set(METHOD_STATUSES)
    assert set(order["properties"]["status"]["enum"]) == set(get_args(OrderStatus))


def test_the_schema_catches_a_wrong_key():
    bad = {"schema": "flexion-order/1", "kind": "framework"}
    with pytest.raises(jsonschema.ValidationError):
        _validate(bad, "order")


@needs_singular
@pytest.mark.parametrize("path", sorted(DATA.glob("*.toml")), ids=lambda p: p.name)
def test_order_json_of_every_framework_file(run_cli, path):
    # a file whose [expect] names a longer limit (local needs minutes there) is validated on
    # the JSON of its time-out: 5 s are enough to produce it
    from pipeline.io.values import read_toml

    limit = "5" if "timeout" in read_toml(path).get("expect", {}) else "30"
    code, out, _ = run_cli("order", path, "--json", "--method", "local", "--timeout", limit)
    obj = json.loads(out)
    assert code == {"ok": 0, "disagree": 1, "undecided": 3, "failed": 3}[obj["outcome"]]
    _validate(obj, "order")
    assert COMMON <= set(obj) and obj["kind"] == "framework"


@needs_singular
def test_order_json_with_every_method(run_cli):
    code, out, _ = run_cli("order", DATA / "flat_triangle.toml", "--json", "--method", "all")
    obj = json.loads(out)
    _validate(obj, "order")
    # nothing pinned: every coordinate is an unknown (the slice removes the trivial motions)
    assert obj["status"] == "ok" and obj["unknowns"] == ["x_A", "y_A", "x_B", "y_B", "x_C", "y_C"]
    assert code == 0 and obj["outcome"] == "ok", code   # every method answers 1 (published)


@needs_singular
def test_order_json_of_a_constraint_file(run_cli):
    code, out, _ = run_cli("order", REPO / "data/cspaces/geometry_vs_kinematics.toml", "--json")
    obj = json.loads(out)
    _validate(obj, "order")
    assert obj["kind"] == "constraints"
    assert code == {"ok": 0, "disagree": 1, "undecided": 3, "failed": 3}[obj["outcome"]], code


@needs_singular
@pytest.mark.parametrize("path", LINKAGE_FILES, ids=lambda p: p.name)
def test_linkage_json_of_every_reference_file(run_cli, path):
    # the Kong-Pfurner 7R's cones of order 3 take over a minute (its published values need
    # order 2: tests/linkages); its JSON is the same shape at order 2
    order = "2" if path.name == "kong_pfurner_7r.toml" else "3"
    code, out, _ = run_cli("linkage", path, "--json", "--order", order)
    obj = json.loads(out)
    _validate(obj, "linkage")
    assert COMMON <= set(obj) and obj["kind"] in ("linkage", "constraints")
    assert code == (0 if obj["status"] == "ok" else 3), (code, obj["status"])


@needs_singular
def test_regress_json(run_cli, tmp_path):
    folder = tmp_path / "data"
    folder.mkdir()
    (folder / "t.toml").write_text((DATA / "flat_triangle.toml").read_text())
    (folder / "c.toml").write_text((REPO / "data/cspaces/geometry_vs_kinematics.toml").read_text())
    code, out, _ = run_cli("regress", folder, "--json", "--method", "local", "--report", "")
    obj = json.loads(out)
    assert code == 0 and obj["all_ok"] is True, code   # both files agree with their values
    _validate(obj, "regress")
    _validate(obj["rows"][0]["result"], "order")
    _validate(obj["kinematic_rows"][0]["result"], "linkage")


@needs_singular
def test_order_json_of_approximate_input(run_cli, write_toml):
    # approximate coordinates: the exact methods say not-applicable, the numerical ones answer
    path = write_toml("""
        name = "flat triangle, approximate"
        dimension = 2
        accuracy = "1e-12"
        pinned = ["A", "C"]
        bars = [["A", "B"], ["B", "C"]]
        [points]
        A = [-1.0, 0.0]
        B = [0.0, 0.0]
        C = [1.0, 0.0]
        """)
    code, out, _ = run_cli("order", path, "--json", "--method", "all")
    obj = json.loads(out)
    _validate(obj, "order")
    assert obj["methods"]["local"]["status"] == "not-applicable"
    assert code == {"ok": 0, "disagree": 1, "undecided": 3, "failed": 3}[obj["outcome"]], code


@needs_singular
def test_regress_reports_bad_files_as_invalid_rows_and_goes_on(run_cli, tmp_path):
    (tmp_path / "folder.toml").mkdir()
    (tmp_path / "syntax.toml").write_text("name = \n")
    (tmp_path / "nan.toml").write_text((DATA / "triangle.toml").read_text().replace(
        "[points]", "[points]\nZ = [nan, 0]"))
    (tmp_path / "huge.toml").write_text("x = " + "1" * 5000 + "\n")
    (tmp_path / "triangle.toml").write_text((DATA / "triangle.toml").read_text())
    blocked = tmp_path / "a-file"
    blocked.write_text("")
    code, out, err = run_cli("regress", tmp_path, "--method", "local", "--json",
                             "--report", blocked / "report")
    obj = json.loads(out)
    status = {Path(r["file"]).name: r["status"] for r in obj["rows"]}
    assert status == {"folder.toml": "INVALID", "syntax.toml": "INVALID", "nan.toml": "INVALID",
                      "huge.toml": "INVALID", "triangle.toml": "ok"}
    assert all(r["error"] for r in obj["rows"] if r["status"] == "INVALID")
    problems = [line for line in err.splitlines()
                if not line.startswith(("[", "batch:"))]  # not progress
    assert code == 4 and len(problems) == 1 and "--report: cannot write" in problems[0]


@pytest.mark.parametrize("command", COMMANDS)
def test_the_keys_every_command_shares_are_described(command):
    # the manual's key tables come from these descriptions (docs/_ext/flexion_reference.py)
    props = json_schema(command)["properties"]
    shared = [k for k in ("schema", "file", "name", "seconds", "message") if k in props]
    assert shared and all(props[k].get("description") for k in shared), command
