"""The first-order method: full rank of the Jacobian at X proves multiplicity 1; anything
else is not decided.  Expected values: the reference files' published multiplicities and
Dehn's theorem (1916: a convex triangulated polyhedron, as a bar framework, is
infinitesimally rigid)."""

from __future__ import annotations

import json

import pytest

from pipeline.api import flexion_order, framework, load
from pipeline.io.values import read_toml
from pipeline.reports.json_schema import json_schema
from pipeline.reports.regression import reference_files
from tests.conftest import DATA

FILES = sorted(reference_files(DATA))


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_never_a_wrong_answer_on_the_reference_files(path):
    (m,) = flexion_order(load(path), ["first-order"]).methods
    published = read_toml(path)["expect"].get("multiplicity")
    order = read_toml(path)["expect"].get("flexion_order")
    if published == 1 or order == 0:
        assert m.status == "ok" and m.multiplicity == 1, m.message
    else:
        assert m.status == "not-decided" and m.multiplicity is None


def test_the_regular_octahedron_is_first_order_rigid():
    # Dehn's theorem; pinned: one vertex, two coordinates of a second, one of a third
    v = {0: [1, 0, 0], 1: [-1, 0, 0], 2: [0, 1, 0], 3: [0, -1, 0], 4: [0, 0, 1], 5: [0, 0, -1]}
    edges = [(i, j) for i in v for j in v if i < j and {i, j} not in ({0, 1}, {2, 3}, {4, 5})]
    (m,) = flexion_order(framework(edges, v), ["first-order"]).methods
    assert len(edges) == 12 and m.status == "ok" and m.multiplicity == 1


def test_approximate_input_is_not_applicable():
    fw = framework([(0, 1), (1, 2), (0, 2)], {0: [0, 0], 1: [1, 0], 2: [0, 1]})
    data = {"name": "t", "dimension": 2, "accuracy": 1e-9,
            "points": {"A": [0.0, 0.0], "B": [1.0, 0.0], "C": [0.0, 1.0]},
            "bars": [["A", "B"], ["B", "C"], ["A", "C"]]}
    from pipeline.api import from_dict

    (m,) = flexion_order(from_dict(data), ["first-order"]).methods
    assert m.status == "not-applicable"
    assert flexion_order(fw, ["first-order"]).multiplicity == 1


def test_not_in_all_and_in_the_json(run_cli):
    import jsonschema

    from pipeline.methods.registry import METHOD_CHOICES

    assert "first-order" not in METHOD_CHOICES["all"] + METHOD_CHOICES["exact"]
    code, out, _ = run_cli("order", DATA / "triangle.toml", "--method", "first-order", "--json")
    obj = json.loads(out)
    jsonschema.validate(obj, json_schema("order"), cls=jsonschema.Draft202012Validator)
    assert code == 0 and obj["methods"]["first-order"]["multiplicity"] == 1
