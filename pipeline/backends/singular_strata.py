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

from math import factorial

from pipeline.algebra.field import Field
from pipeline.backends.runner import CasOutput
from pipeline.backends.singular import (
    ConeData,
    jet_variables,
    linkage_head_lines,
    loop_constraint_lines,
    order_loop_lines,
    parse_cones,
    real_ring,
    ring_lines,
    run,
    rx_ring_lines,
    singular_version,
)


def stratum_cones_script(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                         rows: list[list[int]], field: Field, max_order: int, s: int) -> str:
    """Script for :func:`stratum_cones`.  ``rows[l]`` are the screw coordinates (0-based) kept
    for cycle l (:func:`pipeline.linkages.screws.motion_rows`); joints are 0-based in ``cycles``."""
    lines = linkage_head_lines("R", f"t,{jet_variables(n, max_order)}", screws, field)
    _, extra = real_ring(n, field)
    lines += rx_ring_lines(n, field)
    height = sum(len(r) for r in rows)

    def body(k: int) -> list[str]:
        out = [f"matrix JJ[{height}][{n}];\n"]
        offset = 0
        out += loop_constraint_lines(cycles, k)
        for c, keep in zip(cycles, rows):
            js = ",".join(str(j + 1) for j, _ in c)
            ss = ",".join(str(sg) for _, sg in c)
            out.append(f"matrix Sl = jointScrewSeries(Y, intvec({js}), intvec({ss}), {k});\n")
            for ri, r in enumerate(keep):
                for ci, (j, _) in enumerate(c):
                    out.append(f"JJ[{offset + ri + 1},{j + 1}] = Sl[{r + 1},{ci + 1}];\n")
            out.append("kill Sl;\n")
            offset += len(keep)
        out.append(f"H = H + minorConditions(JJ, {s}, {k});\nkill JJ;\n")
        return out

    lines += order_loop_lines(n, max_order, extra, body)
    return "".join(lines)


def stratum_cones(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                  rows: list[list[int]], field: Field,
                  max_order: int, s: int, timeout: float) -> tuple[list[ConeData], float, str]:
    """The cones ``K^1(L_s) .. K^max_order(L_s)`` of a linkage (module docstring), in the
    format of :func:`pipeline.backends.singular.kinematic_cones`."""
    out = run(stratum_cones_script(n, screws, cycles, rows, field, max_order, s),
              timeout)
    return parse_cones(out), out.seconds, singular_version(out)


def _cspace_head(n: int, equations: list[str], point: list[str], field: Field,
                 max_order: int) -> list[str]:
    """Ring B of the constraint polynomials, their Jacobian, the ring R of the jets and the
    map ``q(j) -> q0_j + sum_i d_i(j) t^i / i!`` (all orders; truncation drops the rest)."""
    lines = [f'LIB "{_lib()}";\n', 'LIB "primdec.lib";\n',
             'print("@@version " + string(system("version")));\n',
             ring_lines("B", f"q(1..{n})", field),
             f"ideal h = {', '.join(equations)};\n", "matrix Jh = jacob(h);\n",
             ring_lines("R", f"t,{jet_variables(n, max_order)}", field)]
    images = []
    for j in range(n):
        # 1/i! in front: Singular reads t^i/m as t^(i/m)
        terms = [f"({point[j]})"] + [f"1/{factorial(i)}*d{i}({j + 1})*t^{i}"
                                     for i in range(1, max_order + 1)]
        images.append(" + ".join(terms))
    lines.append(f"map phi = B, {', '.join(images)};\n")
    lines.append("ideal hh = phi(h);\nmatrix JT = phi(Jh);\n")
    lines.append("intvec wt = 1, 0:(nvars(R) - 1);\n")
    return lines


def _lib() -> str:
    from pipeline.backends.runner import scripts_dir

    return str(scripts_dir() / "flexion_linkage.lib")


def cspace_cones_script(n: int, equations: list[str], point: list[str], field: Field, max_order: int, s: int | None = None) -> str:
    """Script for :func:`cspace_cones`: ``equations`` and ``point`` are texts in ``q(1..n)``
    and ``a`` only (printed by :meth:`Poly.format`)."""
    lines = _cspace_head(n, equations, point, field, max_order)
    _, extra = real_ring(n, field)
    lines += rx_ring_lines(n, field)

    def body(k: int) -> list[str]:
        out = [f"for (i = 1; i <= ncols(hh); i++) {{ H = H + tCoefficients(jet(hh[i], {k}, wt), 1, {k}); }}\n"]
        if s is not None:
            out.append(f"H = H + minorConditions(truncateT(JT, {k}), {s}, {k});\n")
        return out

    lines += order_loop_lines(n, max_order, extra, body)
    return "".join(lines)


def cspace_cones(n: int, equations: list[str], point: list[str], field: Field, max_order: int, s: int | None,
                 timeout: float) -> tuple[list[ConeData], float, str]:
    """The cones ``K^k`` of ``V = {h = 0}`` at ``q0`` (``s = None``) or of its stratum
    ``L_s = {q in V | rank dh/dq < s}`` (module docstring)."""
    out = run(cspace_cones_script(n, equations, point, field, max_order, s), timeout)
    return parse_cones(out), out.seconds, singular_version(out)


def local_dimensions_script(n: int, equations: list[str], point: list[str], field: Field,
                            sizes: list[int]) -> str:
    """Script for :func:`local_dimensions`."""
    shift = ", ".join(f"q({j + 1}) + ({point[j]})" for j in range(n))
    lines = [ring_lines("B", f"q(1..{n})", field),
             f"ideal h = {', '.join(equations)};\n",
             ring_lines("L", f"q(1..{n})", field, "ds"),
             f"map toOrigin = B, {shift};\n",
             "ideal hl = toOrigin(h);\n", "matrix Jl = jacob(hl);\n",
             'print("@@localdim V " + string(dim(std(hl))));\n']
    for s in sizes:
        lines.append(f'print("@@localdim {s} " + string(dim(std(hl + minor(Jl, {s})))));\n')
    return "".join(lines)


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
    qring, extra = real_ring(n, field, rates="q")
    return "".join([
        'LIB "sing.lib";\n', 'LIB "realrad.lib";\n',
        ring_lines("B", f"q(1..{n})", field), f"ideal h = {', '.join(equations)};\n",
        ring_lines("L", f"q(1..{n})", field, "ds"), f"map toOrigin = B, {shift};\n",
        "ideal TC = tangentcone(toOrigin(h));\n",
        qring, f"ideal TR = imap(L, TC){extra};\n",
        'print("@@realtc " + string(dim(std(realrad(TR)))));\n'])


def real_tangent_cone_dimension(n: int, equations: list[str], point: list[str],
                                field: Field,
                                timeout: float) -> int:
    """Dimension of the real points of the algebraic tangent cone of V at q0 (the zero set
    of the lowest forms of all of the ideal, ``tangentcone`` of sing.lib, then ``realrad``).
    Every real point of V near q0 gives a secant direction whose limits lie in it, so
    dimension <= 0 proves that q0 is an isolated real point of V."""
    out = run(real_tangent_cone_script(n, equations, point, field), timeout)
    return int(out.one("realtc"))
