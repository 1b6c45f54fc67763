"""The first-order method: full rank of the Jacobian at X proves multiplicity 1; anything
else is not decided.  Expected values: the reference files' published multiplicities and
Dehn's theorem (1916: a convex triangulated polyhedron, as a bar framework, is
infinitesimally rigid)."""

from __future__ import annotations

import json

import pytest

from pipeline.api import flexion_order, framework, load
from pipeline.io.values import read_toml
from pipeline.reports.regression import reference_files
from tests.conftest import DATA, validate_json

FILES = sorted(reference_files(DATA))


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_never_a_wrong_answer_on_the_reference_files(path):
    (m,) = flexion_order(load(path), ["first-order"], peel=False).methods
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
    from pipeline.methods.registry import METHOD_CHOICES

    assert "first-order" not in METHOD_CHOICES["all"] + METHOD_CHOICES["exact"]
    code, out, _ = run_cli("order", DATA / "triangle.toml", "--method", "first-order", "--json")
    obj = json.loads(out)
    validate_json(obj, "order")
    assert code == 0 and obj["methods"]["first-order"]["multiplicity"] == 1


def _henneberg(n: int, seed: int, collinear_last: bool = False):
    """A random Henneberg type-I framework (each new vertex on two bars to older ones) with
    integer coordinates; optionally the last vertex on the line through its anchors."""
    import random

    rnd = random.Random(seed)
    edges, pos = [(0, 1)], {0: [0, 0], 1: [7, 1]}
    for v in range(2, n):
        a, b = rnd.sample(range(v), 2)
        edges += [(a, v), (b, v)]
        pos[v] = [rnd.randint(-50, 50), rnd.randint(-50, 50)]
        if collinear_last and v == n - 1:
            # the reflection of b in a: on the line ab, not between the anchors
            pos[v] = [2 * pos[a][0] - pos[b][0], 2 * pos[a][1] - pos[b][1]]
    return edges, pos


def test_local_uses_the_first_order_proof_on_large_rigid_systems():
    from pipeline.api import polynomial_system
    from pipeline.backends import singular
    from pipeline.methods.exact_local import FIRST_ORDER_FROM

    edges, pos = _henneberg(30, seed=2)
    fw = framework(edges, pos)
    system = polynomial_system(fw)
    assert system.m >= FIRST_ORDER_FROM
    (m,) = flexion_order(fw, ["local"], peel=False).methods  # a Henneberg construction peels
    assert m.status == "ok" and m.multiplicity == 1
    assert any("Singular not run" in e for e in m.evidence)
    # the independent check: Singular's local standard basis on the same system
    assert singular.local_germ(system, 60).multiplicity == 1


def test_local_runs_singular_when_first_order_does_not_decide():
    # the last vertex on the line through its two anchors: the Jacobian loses rank, so the
    # first-order proof does not apply and Singular must answer (multiplicity > 1)
    edges, pos = _henneberg(30, seed=2, collinear_last=True)
    (m,) = flexion_order(framework(edges, pos), ["local"], peel=False).methods
    assert m.status == "ok" and m.multiplicity > 1
    assert any("rank" in e for e in m.evidence) and not any("Singular not run" in e for e in m.evidence)
