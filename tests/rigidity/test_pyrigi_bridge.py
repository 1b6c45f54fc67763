"""Frameworks to and from PyRigi, and PyRigi as an independent method: its exact rank and
infinitesimal rigidity (sympy's Matrix.rank) against ours (python-flint) on its own database
and on random Laman frameworks, and the hand-copied data files against PyRigi's database."""

from __future__ import annotations

import random

import pytest

from pipeline.api import framework, infinitesimal_rigidity, load
from tests.conftest import DATA

pyrigi = pytest.importorskip("pyrigi")  # a test dependency (pyproject [test])
fws = pytest.importorskip("pyrigi.frameworkDB")

from pipeline.pyrigi_bridge import from_pyrigi, to_pyrigi  # noqa: E402

COPIED = {  # data file -> the PyRigi database entry it copies
    "complete4_plane": lambda: fws.Complete(4, dim=2), "frustum3": lambda: fws.Frustum(3),
    "frustum4": lambda: fws.Frustum(4), "frustum6": lambda: fws.Frustum(6),
    "k33_plus_edge": fws.K33plusEdge, "square": fws.Square, "cube": fws.Cube,
    "three_prism_parallel": lambda: fws.ThreePrism(realization="parallel"),
    "three_prism_flexible": lambda: fws.ThreePrism(realization="flexible"),
    "octahedron_regular": lambda: fws.Octahedron(realization="regular"),
    "octahedron_bricard_line": lambda: fws.Octahedron(realization="Bricard_line"),
    "octahedron_bricard_plane": lambda: fws.Octahedron(realization="Bricard_plane"),
    "k33_collinear": lambda: fws.CompleteBipartite(3, 3, realization="collinear"),
    "second_order_rigid": fws.SecondOrderRigid,
}


@pytest.mark.parametrize("stem", sorted(COPIED))
def test_the_data_files_copy_pyrigis_database(stem):
    ours = load(DATA / "pyrigi" / f"{stem}.toml")
    theirs = from_pyrigi(COPIED[stem]())
    assert ours.points == theirs.points
    assert {frozenset(b) for b in ours.bars} == {frozenset(b) for b in theirs.bars}


@pytest.mark.parametrize("path", sorted((DATA / "pyrigi").glob("*.toml")), ids=lambda p: p.stem)
def test_round_trip_and_pyrigis_rank(path):
    fw = load(path)
    f = to_pyrigi(fw)
    back = from_pyrigi(f)
    assert back.points == fw.points
    assert {frozenset(b) for b in back.bars} == {frozenset(b) for b in fw.bars}
    res = infinitesimal_rigidity(fw)
    assert f.rigidity_matrix_rank() == res.rank
    assert f.is_inf_rigid() == res.infinitesimally_rigid


def test_random_laman_frameworks_agree_with_pyrigi():
    rnd = random.Random(11)
    for n in range(3, 11):
        edges = [(0, 1)]
        for v in range(2, n):
            a, b = rnd.sample(range(v), 2)
            edges += [(a, v), (b, v)]
        pts = rnd.sample([(x, y) for x in range(-3, 4) for y in range(-3, 4)], n)  # small: special positions occur
        fw = framework(edges, {v: list(p) for v, p in enumerate(pts)})
        f = pyrigi.Framework(pyrigi.Graph(edges), {v: list(p) for v, p in enumerate(pts)})
        res = infinitesimal_rigidity(fw)
        assert (f.rigidity_matrix_rank(), f.is_inf_rigid()) == (res.rank, res.infinitesimally_rigid)


def test_refusals_name_the_problem():
    f = pyrigi.Framework(pyrigi.Graph([(0, 1)]), {0: [0, 0], 1: [0.5, 1]})
    with pytest.raises(ValueError, match="vertex 1.*float"):
        from_pyrigi(f)
    pinned = framework([(0, 1), (1, 2)], {0: [0, 0], 1: [1, 0], 2: [2, 1]}, pinned=[0, 2])
    with pytest.raises(ValueError, match="pinned"):
        to_pyrigi(pinned)
