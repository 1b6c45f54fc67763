"""Frameworks to and from PyRigi (``pyrigi.Framework``), when PyRigi is installed; it is not a
dependency of flexion (``pip install pyrigi``).

A PyRigi framework is a graph and a realization (vertex -> list of sympy numbers).  Its
vertices become points ``v0, v1, ...`` (integers) or keep their names; each coordinate is
read through its exact text (``str`` of the sympy number, e.g. ``sqrt(2)/2``), so the
framework is exact over Q or the number field of its radicals; a coordinate flexion cannot
read exactly (a float, ``cos(pi/5)``) is refused with a ValueError naming the vertex.
Back to PyRigi, each coordinate is the sympy expression of its exact value.  The tests
(``tests/rigidity/test_pyrigi_bridge.py``) use PyRigi as an independent method: its exact rank
and infinitesimal rigidity against ours.
"""

from __future__ import annotations

from typing import Any

from pipeline.api import framework
from pipeline.frameworks.model import Framework


def _pyrigi() -> Any:
    try:
        import pyrigi
    except ImportError:
        raise ImportError("PyRigi is not installed (pip install pyrigi)") from None
    return pyrigi


def from_pyrigi(f: Any, name: str = "PyRigi framework") -> Framework:
    """The flexion :class:`Framework` of a ``pyrigi.Framework`` (module docstring)."""
    positions = {}
    for v, point in f.realization(as_points=True).items():
        coords = []
        for k, c in enumerate(point):
            if getattr(c, "is_Float", False) or isinstance(c, float):
                raise ValueError(f"realization: coordinate {k} of vertex {v!r} is the float {c}; "
                                 "flexion needs exact coordinates")
            coords.append(str(c) if not isinstance(c, int) else c)
        positions[v] = coords
    return framework(list(f.graph.edges), positions, name=name)


def to_pyrigi(fw: Framework) -> Any:
    """A ``pyrigi.Framework`` with the bars and exact coordinates of ``fw``; derived points,
    guidance equations and pinned points have no counterpart there and are refused."""
    import sympy

    if fw.derived or fw.equations:
        raise ValueError("framework: derived points and guidance equations have no PyRigi "
                         "counterpart")
    if fw.pinned:
        raise ValueError("framework: pinned points have no PyRigi counterpart (PyRigi removes "
                         "the trivial motions itself)")
    pyrigi = _pyrigi()
    gen = None if fw.field.is_rational else sympy.sympify(fw.field.generator)

    def exact(x) -> Any:
        if fw.field.is_rational:
            v = x.constant_value()
            return sympy.Rational(v.numerator, v.denominator)
        return sympy.nsimplify(sympy.sympify(x.format(["a"]), locals={"a": gen}))

    realization = {p: [exact(c) for c in fw.points[p]] for p in fw.points}
    graph = pyrigi.Graph([tuple(b) for b in fw.bars])
    graph.add_nodes_from(fw.points)
    return pyrigi.Framework(graph, realization)
