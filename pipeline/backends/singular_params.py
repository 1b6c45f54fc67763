"""Singular scripts for linkages with symbolic parameters (``parameters = [...]`` in the
file): the cones K^k over the rational function field ``Q(p1..pm)``, i.e. for generic values
of the parameters (valid outside a proper algebraic subset of parameter space).

The parameters are Singular ring parameters ``p(1..m)`` (transcendental).  Singular allows a
minimal polynomial only with a single parameter, so a field generator ``a`` (a square root in
the screws) becomes the last ring *variable* with its minimal polynomial among the
generators: ``Q(p)[x, a]/(minpoly(a)) = Q(p)(a)[x]`` since the minimal polynomial stays
irreducible over the purely transcendental ``Q(p)``.  The jets are eliminated as in the
direct method (``allLoopConstraints`` and ``kinematicCone`` of ``m2scripts/flexion_linkage.lib``), the components
come from ``minAssGTZ`` over ``Q(p)``.  ``realrad`` has no meaning for symbolic parameters:
a component that is a linear space in x has real dimension = complex dimension (its
equations are real for real parameters); for any other component the complex dimension is
printed as an upper bound of the real one.  Output tags as in
:func:`pipeline.backends.singular.kinematic_cones`.
"""

from __future__ import annotations

import time
from dataclasses import replace

from pipeline.algebra.field import Field
from pipeline.backends.runner import CasTimeout, reads_cas_output
from pipeline.backends.singular import (
    NAME,
    ConeData,
    jet_variables,
    linkage_head_lines,
    parse_cones,
    ring_lines,
    run,
    singular_version,
)
from pipeline.backends.transcript import taped


def parametric_cone_script(n: int, m: int, screws: list[list[str]],
                           cycles: list[list[tuple[int, int]]], field: Field, k: int) -> str:
    """Script for the cone K^k of :func:`parametric_cones`: ``screws`` are texts in ``a`` and
    ``p(1..m)`` printed by :meth:`Poly.format`; over Q(a) the generator ``a`` is a ring
    variable (:func:`~pipeline.backends.singular.ring_lines` with parameters).  The x
    variables come before ``a`` in a block order, so the reduced bases of linear components
    are linear in x (``coneComponents``, ``isLinearIn`` of flexion_linkage.lib)."""
    minpoly = field.minpoly_text()
    order = f"(dp({1 + n * k}),dp(1))" if minpoly else "dp"
    xorder = f"(dp({n}),dp(1))" if minpoly else "dp"
    zeros = "".join(", 0" for _ in range(n * (k - 1)))
    weights = f"1:{n}" + (", 0" if minpoly else "")
    lines = linkage_head_lines("R", f"t,{jet_variables(n, k)}", screws, field, cycles,
                               order, parameters=m)
    lines += [f"ideal Kk = kinematicCone(ideal({minpoly or 0}) + allLoopConstraints(Y, cyc, {k}), "
              f"{n}, {k});\n",
              ring_lines("Rx", f"x(1..{n})", field, xorder, parameters=m),
              f"intvec wx = {weights};\n",
              f"map toX = R, 0, x(1..{n}){zeros}" + (", a" if minpoly else "") + ";\n",
              f"printParametricCone(toX(Kk), wx, {int(k)});\n"]
    return "".join(lines)


@taped("singular_params.parametric_cones")
@reads_cas_output(NAME)
def parametric_cones(n: int, m: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                     field: Field, max_order: int,
                     timeout: float) -> tuple[list[ConeData], str, str]:
    """The cones K^1..K^max_order over ``Q(p1..pm)`` (module docstring), one Singular run per
    order so that the orders finished before a time-out are kept.  Returns the cones, the
    Singular version and ``""`` or the reason the next order was not computed.  Stops after
    the first cone of dimension <= 0.  ``same_as_previous`` compares the reduced bases."""
    deadline = time.perf_counter() + timeout
    cones: list[ConeData] = []
    version = ""
    for k in range(1, max_order + 1):
        left = deadline - time.perf_counter()
        if left <= 0:
            return cones, version, f"K^{k} not computed: the time limit of {timeout:g} s was used up"
        try:
            out = run(parametric_cone_script(n, m, screws, cycles, field, k), left)
        except CasTimeout:
            return cones, version, f"K^{k} did not finish within the time limit of {timeout:g} s"
        version = singular_version(out)
        (cone,) = parse_cones(out)
        same = bool(cones) and set(cones[-1].generators) == set(cone.generators)
        cones.append(replace(cone, same_as_previous=same))
        if cone.complex_dimension <= 0:
            break
    return cones, version, ""
