"""The (2, 3)-pebble game against an independent method: the rank of the rigidity matrix at
random coordinates modulo a prime (:func:`generic_rank_lower_bound`, linear algebra only).
On random graphs the pebble game's independent edges must equal that rank, each rigid
component must be rigid on its own, and no vertex can be added to a component."""

from __future__ import annotations

import itertools
import random

import pytest

from pipeline.rigidity.pebble import generic_rank_lower_bound, pebble_game


def _rank(n, edges):
    return max(generic_rank_lower_bound(n, edges, 2, seed=s) for s in range(2))


@pytest.mark.parametrize("seed", range(4))
def test_pebble_game_matches_the_random_rank(seed):
    rnd = random.Random(seed)
    for _ in range(40):
        n = rnd.randint(2, 9)
        all_edges = list(itertools.combinations(range(n), 2))
        edges = rnd.sample(all_edges, rnd.randint(0, min(20, len(all_edges))))
        game = pebble_game(n, edges)
        assert game.independent == _rank(n, edges), edges
        assert game.independent + len(game.redundant) == len(edges)
        for comp in game.components:
            index = {v: i for i, v in enumerate(comp)}
            sub = [(index[a], index[b]) for a, b in edges if a in index and b in index]
            assert _rank(len(comp), sub) == 2 * len(comp) - 3, (edges, comp)
            for w in set(range(n)) - set(comp):
                grown = edges + [(w, x) for x in comp]
                assert _rank(n, grown) > _rank(n, edges), ("component not maximal", edges, comp, w)
        for a, b in edges:
            assert any(a in c and b in c for c in game.components)


def test_laman_examples():
    k4 = list(itertools.combinations(range(4), 2))
    g = pebble_game(4, k4)
    assert g.rigid and g.independent == 5 and len(g.redundant) == 1
    bowtie = [(0, 1), (1, 2), (2, 0), (2, 3), (3, 4), (4, 2)]  # two triangles sharing vertex 2
    g = pebble_game(5, bowtie)
    assert not g.rigid and g.components == [[0, 1, 2], [2, 3, 4]]
    k33 = [(i, j) for i in range(3) for j in range(3, 6)]  # Laman: 9 = 2 * 6 - 3
    assert pebble_game(6, k33).rigid


def test_bad_parameters_are_named():
    with pytest.raises(ValueError, match="l: "):
        pebble_game(3, [(0, 1)], k=2, l=4)
