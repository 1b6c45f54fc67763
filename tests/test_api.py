"""The public Python API (pipeline.api): models from graphs and files, the methods by name,
and one clear ValueError naming the parameter for bad arguments."""

from __future__ import annotations

from fractions import Fraction

import networkx as nx
import pytest

import pipeline
from pipeline.errors import DefinitionError
from tests.conftest import DATA, REPO, needs_singular

FLAT = {0: [0, 0], 1: [1, 0], 2: [2, 0]}


def test_vertex_names_and_exact_coordinates():
    fw = pipeline.framework([("A", "B"), (1, "A")], {"A": [0, 0], "B": ["1/2", 0],
                                                    1: [Fraction(1, 3), "sqrt(2)"]})
    assert fw.bars == (("A", "B"), ("v1", "A"))
    assert fw.dimension == 2 and not fw.field.is_rational and fw.field.generator == "sqrt(2)"


def test_networkx_graph_keeps_isolated_vertices():
    g = nx.Graph([(0, 1)])
    g.add_node(2)
    fw = pipeline.framework(g, {0: [0, 0], 1: [1, 0], 2: [5, 5]})
    assert set(fw.points) == {"v0", "v1", "v2"}


@pytest.mark.parametrize("graph, positions, kwargs, message", [
    ([(0, 1)], {0: [0, 0], 1: [0.5, 0]}, {}, "positions: the coordinate 0 of 1 is 0.5"),
    ([(0, 1)], {0: [0, 0]}, {}, "positions: vertex 1 has no position"),
    ([(0, 1)], {0: [0, 0], 1: [1, 0, 0]}, {}, "positions: every vertex"),
    ([(0, -1)], {0: [0, 0], -1: [1, 0]}, {}, "graph: vertex -1"),
    ([(0, "v0")], {0: [0, 0], "v0": [1, 0]}, {}, "graph: two vertices"),
    ([(0, 1)], {0: [0, 0], 1: [1, 0]}, {"pinned": [7]}, "pinned: 7 is not a vertex"),
    ([(0, 1, 2)], FLAT, {}, "graph: the edge"),
    ([(0, 1), (1, 0)], {0: [0, 0], 1: [1, 0]}, {}, "<python>: bars[1]: duplicate bar"),
])
def test_bad_arguments_name_the_parameter(graph, positions, kwargs, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace("[", r"\[")):
        pipeline.framework(graph, positions, **kwargs)


def test_unknown_method_is_refused_before_any_work():
    fw = pipeline.framework([(0, 1), (1, 2)], FLAT, pinned=[0, 2])
    with pytest.raises(ValueError, match="methods: unknown method 'fast'"):
        pipeline.flexion_order(fw, "fast")
    with pytest.raises(ValueError, match="methods: unknown method 'fast'"):
        pipeline.flexion_order(fw, ["local", "fast"])


def test_models_from_files_and_dicts():
    assert isinstance(pipeline.load(DATA / "triangle.toml"), pipeline.Framework)
    assert isinstance(pipeline.load(REPO / "data/linkages/planar_4bar.toml"), pipeline.Linkage)
    cs = pipeline.load(REPO / "data/cspaces/geometry_vs_kinematics.toml")
    assert isinstance(cs, pipeline.ConstraintSpace)
    assert pipeline.polynomial_system(cs).m == cs.n
    fw = pipeline.from_dict({"name": "t", "dimension": 2, "points": {"A": [0, 0], "B": [1, 0]},
                             "bars": [["A", "B"]], "pinned": ["A", "B"]})
    assert len(pipeline.polynomial_system(fw).equations) == 1
    with pytest.raises(DefinitionError, match="<python>: dimension: must be 2 or 3"):
        pipeline.from_dict({"name": "t", "dimension": 4, "points": {"A": [0, 0]}})


def test_kinematic_analysis_needs_a_linkage():
    with pytest.raises(DefinitionError, match="a framework file"):
        pipeline.kinematic_analysis(DATA / "triangle.toml")


@needs_singular
def test_flat_triangle_from_a_graph_has_flexion_order_one():
    # seed 001, Tarnai's Leonardo structure for mu = 1: the flat triangle is 2-rigid
    fw = pipeline.framework(nx.path_graph(3), FLAT, pinned=[0, 2])
    res = pipeline.flexion_order(fw, ["local", "dual"])
    assert (res.flexion_order, res.multiplicity, res.agree) == (1, 2, True)
    assert [m.method for m in res.methods] == ["local", "dual"]


@needs_singular
def test_square_from_networkx_flexes():
    # a 4-cycle in the plane is a four-bar: a continuous flex through X (infinite order)
    sq = pipeline.framework(nx.cycle_graph(4), {0: [0, 0], 1: [1, 0], 2: [1, 1], 3: [0, 1]})
    assert pipeline.flexion_order(sq).flexion_order == "inf"


def test_bars_may_end_at_derived_points():
    # v0, v1 pinned, N their midpoint, one bar N-v2: v2 swings on a circle about N (a real
    # one-parameter motion), so the flexion order is infinity; the same as a definition file
    from pipeline.api import flexion_order, framework, from_dict

    fw = framework([(0, 1), ("N", 2)], {0: [0, 0], 1: [2, 0], 2: [1, 1]},
                   derived={"N": "(v0 + v1)/2"}, pinned=[0, 1])
    assert fw.bars == (("v0", "v1"), ("N", "v2"))
    same = from_dict({"name": "framework", "dimension": 2, "pinned": ["v0", "v1"],
                      "bars": [["v0", "v1"], ["N", "v2"]], "derived": {"N": "(v0 + v1)/2"},
                      "points": {"v0": [0, 0], "v1": [2, 0], "v2": [1, 1]}})
    assert (fw.points, fw.derived, fw.bars) == (same.points, same.derived, same.bars)
    assert flexion_order(fw, ["local"]).flexion_order == "inf"
