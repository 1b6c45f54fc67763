"""Singular scripts for the rank stratification and for configuration spaces given by
constraint equations (seed 000 L1846-L1870 and L124-L131).

- :func:`stratum_cones`: the cones ``K^k(L_s)`` of ``L_s = {q in V | rank J(q) < s}`` of a
  linkage: the loop constraints of order 1..k together with the coefficients of t^0..t^k of
  every s-minor of ``J(q(t))`` (``minorConditions`` of ``m2scripts/flexion_linkage.lib``), the
  higher jets eliminated.
- :func:`cspace_cones`: the same for ``V = h^(-1)(0)`` given by polynomials ``h`` in
  ``q(1..n)`` at a point ``q0``: ``h(q0 + sum_i d_i t^i/i!)`` to order k, and, for a
  stratum, the s-minors of the Jacobian ``dh/dq`` along the jet.
- :func:`local_dimensions`: the complex local dimension ``dim_q0`` of V and of the strata,
  from a standard basis in a local ordering (``ds``) after moving q0 to the origin.

Scripts are built from generated names (``q(j)``, ``d1(j)``, ``a``) and coefficients
printed by :meth:`Poly.format`; nothing from a definition file is pasted.
"""

from __future__ import annotations

from pipeline.algebra.field import Field
from pipeline.backends.runner import CasOutput, reads_cas_output
from pipeline.backends.singular import (
    NAME,
    ConeData,
    cone_loop_lines,
    intvec_text,
    jet_variables,
    library_line,
    linkage_head_lines,
    parse_cones,
    real_ring,
    ring_lines,
    run,
    singular_version,
)
from pipeline.backends.transcript import taped


def stratum_cones_script(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                         rows: list[list[int]], field: Field, max_order: int, s: int) -> str:
    """Script for :func:`stratum_cones`.  ``rows[l]`` are the screw coordinates (0-based) kept
    for cycle l (:func:`pipeline.linkages.screws.motion_rows`); joints are 0-based in ``cycles``."""
    lines = linkage_head_lines("R", f"t,{jet_variables(n, max_order)}", screws, field, cycles)
    lines.append(f"list rows = list({', '.join(intvec_text([r + 1 for r in keep]) for keep in rows)});\n")
    lines += cone_loop_lines(
        n, field, max_order, "R",
        f"kinematicCone(allLoopConstraints(Y, cyc, k) "
        f"+ stratumConditions(Y, cyc, rows, {n}, {s}, k), {n}, k)")
    return "".join(lines)


@taped("singular_strata.stratum_cones")
@reads_cas_output(NAME)
def stratum_cones(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                  rows: list[list[int]], field: Field,
                  max_order: int, s: int, timeout: float) -> tuple[list[ConeData], float, str]:
    """The cones ``K^1(L_s) .. K^max_order(L_s)`` of a linkage (module docstring), in the
    format of :func:`pipeline.backends.singular.kinematic_cones`."""
    out = run(stratum_cones_script(n, screws, cycles, rows, field, max_order, s), timeout)
    return parse_cones(out), out.seconds, singular_version(out)


def _cspace_head(n: int, equations: list[str], point: list[str], field: Field,
                 max_order: int) -> list[str]:
    """Ring B of the constraint polynomials, their Jacobian, the ring R of the jets and the
    map ``q(j) -> q0_j + sum_i d_i(j) t^i / i!`` (``jetImages``; all orders, truncation drops
    the rest)."""
    return [library_line("flexion_linkage.lib"), 'LIB "primdec.lib";\n',
            'print("@@version " + string(system("version")));\n',
            ring_lines("B", f"q(1..{n})", field),
            f"ideal h = {', '.join(equations)};\n", "matrix Jh = jacob(h);\n",
            ring_lines("R", f"t,{jet_variables(n, max_order)}", field),
            f"ideal q0 = {', '.join(f'({x})' for x in point)};\n",
            f"map phi = B, jetImages(q0, {n}, {max_order});\n",
            "ideal hh = phi(h);\nmatrix JT = phi(Jh);\n"]


def cspace_cones_script(n: int, equations: list[str], point: list[str], field: Field,
                        max_order: int, s: int | None = None) -> str:
    """Script for :func:`cspace_cones`: ``equations`` and ``point`` are texts in ``q(1..n)``
    and ``a`` only (printed by :meth:`Poly.format`)."""
    lines = _cspace_head(n, equations, point, field, max_order)
    conditions = "constraintJetConditions(hh, k)"
    if s is not None:
        conditions += f" + minorConditions(truncateT(JT, k), {s}, k)"
    lines += cone_loop_lines(n, field, max_order, "R",
                             f"kinematicCone({conditions}, {n}, k)")
    return "".join(lines)


@taped("singular_strata.cspace_cones")
@reads_cas_output(NAME)
def cspace_cones(n: int, equations: list[str], point: list[str], field: Field, max_order: int,
                 s: int | None, timeout: float) -> tuple[list[ConeData], float, str]:
    """The cones ``K^k`` of ``V = {h = 0}`` at ``q0`` (``s = None``) or of its stratum
    ``L_s = {q in V | rank dh/dq < s}`` (module docstring)."""
    out = run(cspace_cones_script(n, equations, point, field, max_order, s), timeout)
    return parse_cones(out), out.seconds, singular_version(out)


def local_dimensions_script(n: int, equations: list[str], point: list[str], field: Field,
                            sizes: list[int]) -> str:
    """Script for :func:`local_dimensions`."""
    shift = ", ".join(f"q({j + 1}) + ({point[j]})" for j in range(n))
    return "".join([
        ring_lines("B", f"q(1..{n})", field), f"ideal h = {', '.join(equations)};\n",
        ring_lines("L", f"q(1..{n})", field, "ds"), f"map toOrigin = B, {shift};\n",
        "ideal hl = toOrigin(h);\n", "matrix Jl = jacob(hl);\n",
        'print("@@localdim V " + string(dim(std(hl))));\n',
        f"intvec sizes = {', '.join(str(s) for s in sizes) if sizes else '0'};\n",
        f"for (int i = 1; i <= {len(sizes)}; i++)\n",
        '{ print("@@localdim " + string(sizes[i]) + " " + string(dim(std(hl + minor(Jl, sizes[i]))))); }\n'])


@taped("singular_strata.local_dimensions")
@reads_cas_output(NAME)
def local_dimensions(n: int, equations: list[str], point: list[str], field: Field,
                     sizes: list[int], timeout: float) -> tuple[dict[str, int], float]:
    """Complex local dimensions at q0 of V (key ``"V"``) and of ``L_s`` (key ``str(s)``):
    the Krull dimension of the localisation, from a ``ds`` standard basis (dimension -1
    means q0 is not in the set)."""
    out: CasOutput = run(local_dimensions_script(n, equations, point, field, sizes), timeout)
    dims = {}
    for line in out.tags.get("localdim", []):
        key, d = line.split()
        dims[key] = int(d)
    return dims, out.seconds


def real_tangent_cone_script(n: int, equations: list[str], point: list[str],
                             field: Field) -> str:
    """Script for :func:`real_tangent_cone_dimension`."""
    shift = ", ".join(f"q({j + 1}) + ({point[j]})" for j in range(n))
    qring = real_ring(n, field, rates="q")
    return "".join([
        'LIB "sing.lib";\n', 'LIB "realrad.lib";\n',
        ring_lines("B", f"q(1..{n})", field), f"ideal h = {', '.join(equations)};\n",
        ring_lines("L", f"q(1..{n})", field, "ds"), f"map toOrigin = B, {shift};\n",
        "ideal TC = tangentcone(toOrigin(h));\n",
        qring, "ideal TR = imap(L, TC) + fixA;\n",
        'print("@@realtc " + string(dim(std(realrad(TR)))));\n'])


@taped("singular_strata.real_tangent_cone_dimension")
@reads_cas_output(NAME)
def real_tangent_cone_dimension(n: int, equations: list[str], point: list[str],
                                field: Field,
                                timeout: float) -> int:
    """Dimension of the real points of the algebraic tangent cone of V at q0 (the zero set
    of the lowest forms of all of the ideal, ``tangentcone`` of sing.lib, then ``realrad``).
    Every real point of V near q0 gives a secant direction whose limits lie in it, so
    dimension <= 0 proves that q0 is an isolated real point of V."""
    out = run(real_tangent_cone_script(n, equations, point, field), timeout)
    return out.integer("realtc")
