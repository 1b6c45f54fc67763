"""Text tables for people (the JSON form is ``FlexionResult.to_json``)."""

from __future__ import annotations

from pipeline.methods.results import INF, FlexionResult, MethodResult


def answer_text(m: MethodResult) -> str:
    if not m.answered:
        return m.status
    if m.infinite:
        d = f" (local dim {m.local_dimension})" if m.local_dimension else ""
        return f"infinity{d}"
    return f"order {m.flexion_order}"


def table(rows: list[list[str]], header: list[str]) -> str:
    widths = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()
    return "\n".join([line(header), line(["-" * w for w in widths])] + [line(r) for r in rows])


def flexion_text(res: FlexionResult) -> str:
    out = [f"{res.name}  ({res.file})",
           f"  system: {res.unknowns} unknowns, {res.equations} equations over {res.field}",
           f"  trivial motions: {res.trivial_motions}"]
    if res.peel_summary:
        out.append(f"  {res.peel_summary}")
    rows = [[m.method, m.backend or "-", answer_text(m),
             "-" if m.multiplicity is None else str(m.multiplicity), f"{m.seconds:.3f}"]
            for m in res.methods]
    out.append("  " + table(rows, ["method", "backend", "answer", "mult", "seconds"]).replace("\n", "\n  "))
    for m in res.methods:
        for e in m.evidence:
            out.append(f"  [{m.method}] {e}")
        if m.message:
            out.append(f"  [{m.method}] could not answer: {m.message}")
    n = len(res.answers)
    if not res.agree:
        out.append("  !! DISAGREEMENT: " + "; ".join(
            f"{m.method} says {answer_text(m)}" for m in res.answers))
    elif n == 0:
        out.append("  => no method answered")
    elif res.flexion_order == INF:
        out.append(f"  => flexion order infinity: X lies on a component of complex dimension >= 1 "
                   f"({n} of {len(res.methods)} methods); real branch through X: {res.real_branch}")
    else:
        out.append(f"  => flexion order {res.flexion_order} (multiplicity {res.multiplicity}): "
                   f"{n} of {len(res.methods)} methods answered and agree")
    return "\n".join(out)


def _word(v) -> str:
    """A :class:`~pipeline.kinematics.results.Verdict` for people: yes, no, or why not."""
    if v is None or (v.value is None and not v.reason):
        return "not decided"
    return v.reason if v.value is None else ("yes" if v.value else "no")


def linkage_text(res) -> str:
    """People's view of a :class:`~pipeline.kinematics.results.LinkageResult`."""
    out = _linkage_head_lines(res) + _cone_table_lines(res)
    if res.proof:
        out.append(f"  proven: {res.proof}")
    if res.status != "ok":
        out.append(f"  => {res.status}: {res.message}")
        return "\n".join(out)
    out += _verdict_lines(res) + _strata_lines(res)
    out += [f"  !! DISAGREEMENT: {line}" for line in res.disagreements]
    return "\n".join(out)


def _linkage_head_lines(res) -> list[str]:
    """The file, the field, the unknowns or joints and cycles, rank J and delta_diff."""
    out = [f"{res.name}  ({res.file})",
           f"  numbers in {res.field}" if res.field != "Q" else "  numbers in Q"]
    if res.kind == "constraints":
        return out + [f"  {res.joints} unknowns {', '.join(res.unknowns)}; their rates are "
                      f"x1..x{res.joints} in that order",
                      f"  rank J(q0) = {res.rank_j}: delta_diff = {res.delta_diff}"
                      + ("  (constraint singularity: the constraints are dependent at q0)"
                         if res.constraint_singularity else ""),
                      f"  complex local dimension of V at q0: {res.complex_local_dimension}"]
    return out + [f"  {res.joints} joints, {len(res.cycles)} fundamental cycle(s): "
                  + "; ".join("(" + " ".join(c) + ")" for c in res.cycles),
                  f"  rank J(0) = {res.rank_j} of {6 * len(res.cycles)} rows: delta_diff = "
                  f"{res.delta_diff}"
                  + ("  (constraint singularity: the loop constraints are dependent at q = 0)"
                     if res.constraint_singularity else ""),
                  f"  CKG mobility count: {res.mobility['count']} (motion space of dimension "
                  f"{res.mobility['motion_space_dimension']}); spatial formula: "
                  f"{res.mobility['spatial_count']}"]


def _cone_table_lines(res) -> list[str]:
    rows = []
    for c in res.cones:
        for i, comp in enumerate(c.components):
            rows.append([f"K^{c.order}" if i == 0 else "", str(c.real_dimension) if i == 0 else "",
                         str(comp.real_dimension), str(comp.complex_dimension),
                         "V(" + ", ".join(comp.equations) + ")"])
    if not rows:
        return []
    return ["  " + table(rows, ["cone", "real dim", "component real dim", "complex dim",
                                "component"]).replace("\n", "\n  ")]


def _verdict_lines(res) -> list[str]:
    """kappa, delta_loc, shakiness and the singularity and redundancy statements (under
    C^K V = K^kappa when that is not proven)."""
    head = (f"  => C^K V = K^{res.kappa} (proven)" if res.kappa_proven else
            f"  => K^{res.kappa} = ... = K^{res.cones[-1].order}: seed 000 takes C^K V = K^{res.kappa}"
            " (not proven: the cones could shrink at a higher order)")
    ckg = f", CKG count {res.mobility['count']}" if res.mobility else ""
    if res.isolated:
        head += "\n     q is an isolated point of V: K^1 or K^2 = {0} over R (second-order argument)"
    out = [head,
           f"     delta_loc = dim C^K V = {res.delta_loc} (real dimension; delta_diff = "
           f"{res.delta_diff}{ckg})",
           f"     shaky of order {res.shaky_order} (kappa - 1, seed 000 L1742)" if res.shaky_order
           else "     not shaky (the cones do not shrink)"]
    st = {"c_space_singularity": res.c_space_singularity,
          "kinematic_singularity": res.kinematic_singularity,
          "underconstrained": res.underconstrained,
          "input_singularity": res.input_singularity,
          "output_singularity": res.output_singularity} if res.kappa_proven else res.if_stable
    lead = "     " if res.kappa_proven else f"     if C^K V = K^{res.kappa}: "
    out.append(lead + f"c-space singularity: {_word(st['c_space_singularity'])}; kinematic "
               f"singularity: {_word(st['kinematic_singularity'])}; underconstrained: "
               f"{_word(st['underconstrained'])}")
    redundancy = []
    for key, label in (("overconstrained", "overconstrained"),
                       ("rank_deficient", "rank deficient on V")):
        value = getattr(res, key)
        if value is not None and value.value is None and value.reason and res.if_stable \
                and key in res.if_stable:
            redundancy.append(f"{label}: {_word(res.if_stable[key])} if C^K V = K^{res.kappa}")
        else:
            redundancy.append(f"{label}: {_word(value)}")
    out.append("     " + "; ".join(redundancy))
    io = [f"{k.split('_')[0]} singularity: {_word(st[k])}"
          for k in ("input_singularity", "output_singularity") if k in st and st[k] is not None]
    if io:
        out.append(lead + "; ".join(io))
    return out


def _strata_lines(res) -> list[str]:
    """The rank strata C^K L_s of a linkage or constraint-equation result."""
    if not res.rank_strata:
        return []
    out = ["  rank strata L_s = {q in V | rank J(q) < s}:"]
    for st in res.rank_strata:
        if st.status != "ok":
            out.append(f"    L_{st.below}: {st.status}: {st.message}")
            continue
        last = st.cones[-1]
        what = ("= {0} (proven)" if st.zero_order else
                f"in K^{last.order}(L_{st.below}), real dimension {last.real_dimension}")
        extra = f"; equal to K^{last.order}(V)" if st.same_as_v else ""
        local = ("" if st.complex_local_dimension is None else
                 f"; complex local dimension of L_{st.below}: {st.complex_local_dimension}")
        comps = "; ".join("V(" + ", ".join(c.equations) + ")" for c in last.components
                          if c.real_dimension > 0)
        out.append(f"    C^K L_{st.below} {what}{extra}{local}" + (f": {comps}" if comps else ""))
    return out
