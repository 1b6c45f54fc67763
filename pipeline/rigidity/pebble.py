"""Generic rigidity by the (k, l)-pebble game (``docs/background.md``, "Generic rigidity").

A graph is (k, l)-sparse if every subgraph on n' vertices with at least one edge has at most
k n' - l edges, and (k, l)-tight if moreover it has k n - l edges.  By Laman's theorem (1970,
"On graphs and the rigidity of plane skeletal structures") a graph is generically minimally
rigid in the plane iff it is (2, 3)-tight; so the plane generic rank of the rigidity matrix is
the size of a maximal (2, 3)-sparse subset of edges, and a graph is generically rigid iff
that size is 2n - 3.  The pebble game of Jacobs and Hendrickson (1997) in the form of Lee
and Streinu ("Pebble game algorithms and sparse graphs", Discrete Math. 308 (2008)) finds
such a subset: every vertex starts with k pebbles; an edge uv is accepted iff l + 1 pebbles
can be gathered on u and v (moving a pebble reverses a directed edge), and then one of them
covers the edge.  With l pebbles gathered on an accepted edge uv, the vertices that cannot
reach a free pebble form the rigid component spanned by uv (Lee and Streinu, section 6).

In dimension 3 no such count characterises rigidity; :func:`generic_rank_lower_bound` gives
the rank at random integer coordinates modulo a prime, a proven lower bound of the generic
rank (equal to it with high probability).

>>> game = pebble_game(4, [(0, 1), (1, 2), (2, 0), (2, 3), (3, 0)])  # the diamond
>>> game.independent, game.rigid, game.components
(5, True, [[0, 1, 2, 3]])
>>> pebble_game(4, [(0, 1), (1, 2), (2, 3)]).rigid
False
"""

from __future__ import annotations

import random
from dataclasses import dataclass


@dataclass(frozen=True)
class PebbleGame:
    """``independent``: the accepted edges (a maximal (k, l)-sparse subset), ``redundant``
    the others; ``rigid``: independent == k n - l (the graph is generically rigid, for
    (2, 3) in the plane); ``components``: the rigid components (vertex lists, each spanning
    at least one edge), sorted."""

    k: int
    l: int
    vertices: int
    independent: int
    redundant: list[tuple[int, int]]
    rigid: bool
    components: list[list[int]]


def pebble_game(n: int, edges: list[tuple[int, int]], k: int = 2, l: int = 3) -> PebbleGame:
    """The (k, l)-pebble game on vertices ``0..n-1`` (module docstring); ``0 <= l < 2k``."""
    if not 0 <= l < 2 * k:
        raise ValueError(f"l: the pebble game needs 0 <= l < 2k, got k = {k}, l = {l}")
    pebbles = [k] * n
    out: list[list[int]] = [[] for _ in range(n)]  # out[u]: heads of the edges directed from u
    accepted: list[tuple[int, int]] = []
    redundant: list[tuple[int, int]] = []
    for u, v in edges:
        if u == v:
            redundant.append((u, v))
            continue
        if _gather(u, v, l + 1, pebbles, out):
            pebbles[u] -= 1
            out[u].append(v)
            accepted.append((u, v))
        else:
            redundant.append((u, v))
    components = _components(n, accepted, l, pebbles, out)
    rigid = len(accepted) == k * n - l if n >= 2 else True
    return PebbleGame(k, l, n, len(accepted), redundant, rigid, components)


def _gather(u: int, v: int, want: int, pebbles: list[int], out: list[list[int]]) -> bool:
    """Move pebbles onto u and v (by reversing paths to free pebbles) until they hold
    ``want`` together; False if impossible (the state is left consistent either way)."""
    while pebbles[u] + pebbles[v] < want:
        if not (_fetch(u, {u, v}, pebbles, out) or _fetch(v, {u, v}, pebbles, out)):
            return False
    return True


def _fetch(root: int, locked: set[int], pebbles: list[int], out: list[list[int]]) -> bool:
    """Bring one free pebble to ``root`` along a directed path from it, reversing the path;
    pebbles on ``locked`` vertices are not taken."""
    parent = {root: None}
    stack = [root]
    while stack:
        x = stack.pop()
        for y in out[x]:
            if y in parent:
                continue
            parent[y] = x
            if pebbles[y] > 0 and y not in locked:
                pebbles[y] -= 1
                pebbles[root] += 1
                while parent[y] is not None:  # reverse the path root -> ... -> y
                    p = parent[y]
                    out[p].remove(y)
                    out[y].append(p)
                    y = p
                return True
            stack.append(y)
    return False


def _components(n: int, accepted: list[tuple[int, int]], l: int, pebbles: list[int],
                out: list[list[int]]) -> list[list[int]]:
    """Rigid components: for each accepted edge uv not yet covered, gather l pebbles on u, v;
    the vertices that cannot reach a free pebble (other than those on u and v) form the
    component of uv."""
    found: list[frozenset[int]] = []
    touched = {x for e in accepted for x in e}
    for u, v in accepted:
        if any(u in c and v in c for c in found):
            continue
        _gather(u, v, l, pebbles, out)
        reaches = set()
        into: list[list[int]] = [[] for _ in range(n)]
        for x in range(n):
            for y in out[x]:
                into[y].append(x)
        stack = [x for x in range(n) if pebbles[x] > 0 and x not in (u, v)]
        reaches.update(stack)
        while stack:
            y = stack.pop()
            for x in into[y]:
                if x not in reaches and x not in (u, v):
                    reaches.add(x)
                    stack.append(x)
        found.append(frozenset(x for x in touched if x not in reaches))
    return sorted(sorted(c) for c in set(found))


def generic_rank_lower_bound(n: int, edges: list[tuple[int, int]], dimension: int,
                             seed: int = 0, prime: int = 2 ** 31 - 1) -> int:
    """The rank of the rigidity matrix at random coordinates in ``[0, prime)`` modulo
    ``prime``: a lower bound of the generic rank over Q (a minor nonzero modulo p is nonzero
    over Q), equal to it unless the random point lies on the zero set of every maximal
    nonvanishing minor (probability at most deg / p by the Schwartz-Zippel lemma)."""
    import flint

    rng = random.Random(seed)
    x = [[rng.randrange(prime) for _ in range(dimension)] for _ in range(n)]
    rows = []
    for u, v in edges:
        row = [0] * (dimension * n)
        for c in range(dimension):
            row[dimension * u + c] = (x[u][c] - x[v][c]) % prime
            row[dimension * v + c] = (x[v][c] - x[u][c]) % prime
        rows.append(row)
    if not rows:
        return 0
    return flint.nmod_mat(rows, prime).rank()
