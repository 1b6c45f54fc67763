"""One case and one analysis, as a worker runs it: the answer in a few keys, the whole
evidence (the command's ``--json`` object), the CAS versions, the status and the time.

Everything here is plain data (picklable), so that a Dask worker on another machine can run
it; nothing raises: bad input, a CAS that failed and an unexpected error each become a row
with their status and message.
"""

from __future__ import annotations

import time
import traceback
from typing import Any

from pipeline.backends.runner import CasError
from pipeline.batch.jobfile import Analysis, Case
from pipeline.errors import DefinitionError

STATUSES = ("ok", "disagree", "no-answer", "not-decided", "bad-input", "cas-error", "error")


def _backends(obj: Any) -> set[str]:
    """Every ``backend`` string in a result's JSON object (nested)."""
    found: set[str] = set()
    if isinstance(obj, dict):
        for k, v in obj.items():
            if k == "backend" and isinstance(v, str) and v:
                found.add(v)
            else:
                found |= _backends(v)
    elif isinstance(obj, list):
        for v in obj:
            found |= _backends(v)
    return found


def _order(model: Any, analysis: Analysis, timeout: float) -> tuple[str, dict, dict]:
    from pipeline.analyses.order import ORDER, OrderOptions
    from pipeline.analyses.protocol import BATCH_STATUS, run

    res = run(ORDER, model, OrderOptions(timeout=timeout, methods=analysis.methods,
                                         model=analysis.model or "bar-plate"))
    return BATCH_STATUS[res.outcome], {"flexion_order": res.flexion_order,
                                       "multiplicity": res.multiplicity,
                                       "agree": res.agree}, res.to_json()


def _infinitesimal(model: Any, analysis: Analysis, timeout: float) -> tuple[str, dict, dict]:
    from pipeline.analyses.infinitesimal import INFINITESIMAL, InfinitesimalOptions
    from pipeline.analyses.protocol import BATCH_STATUS, run

    res = run(INFINITESIMAL, model, InfinitesimalOptions(timeout=timeout))
    evidence = res.to_json()
    return (BATCH_STATUS[res.outcome],
            {"rank": res.rank, "infinitesimally_rigid": res.infinitesimally_rigid,
             "prestress_stable": res.second_order.prestress_stable,
             "second_order_rigid": res.second_order.second_order_rigid,
             "verdict": evidence["verdict"]}, evidence)


def _shakiness(model: Any, analysis: Analysis, timeout: float) -> tuple[str, dict, dict]:
    from pipeline.analyses.protocol import BATCH_STATUS, run
    from pipeline.analyses.shakiness import SHAKINESS, ShakinessOptions

    res = run(SHAKINESS, model, ShakinessOptions(timeout=timeout))
    return BATCH_STATUS[res.outcome], {"point_level": res.point_level,
                                       "predicted_multiplicity": res.predicted_multiplicity,
                                       "engine_multiplicity": res.engine_multiplicity,
                                       "agree": res.agree}, res.to_json()


def _linkage(model: Any, analysis: Analysis, timeout: float) -> tuple[str, dict, dict]:
    from pipeline.analyses.linkage import LINKAGE, LinkageOptions
    from pipeline.analyses.protocol import BATCH_STATUS, run

    res = run(LINKAGE, model, LinkageOptions(timeout=timeout))
    evidence = res.to_json()
    return BATCH_STATUS[res.outcome], {k: evidence.get(k) for k in (
        "delta_diff", "delta_loc", "shaky_order", "kappa")}, evidence


def _hierarchy(model: Any, analysis: Analysis, timeout: float) -> tuple[str, dict, dict]:
    """``flexion rpr hierarchy``: the answer names the first finite level (the rest off the
    line q0 = q1 = 0 is a set of points), its points and its real points by both exact
    counts (Singular's Sturm-Habicht ``nrroots``, sympy's isolation; ``None`` where a chart
    was not counted)."""
    from pipeline.analyses.hierarchy import HIERARCHY, HierarchyOptions
    from pipeline.analyses.protocol import BATCH_STATUS, run

    res = run(HIERARCHY, model, HierarchyOptions(levels=analysis.levels, timeout=timeout,
                                                 check_poses=analysis.check))
    finite = res.first_finite
    answer = {"degrees": [lv.degree for lv in res.levels],
              "finite_level": finite.level if finite is not None else None,
              "points": finite.points if finite is not None else None,
              "points_with_multiplicity": (sum(p.data.length for p in finite.parts)
                                           if finite is not None and finite.parts else None),
              "real_points": finite.real_points if finite is not None else None,
              "real_points_sympy": finite.real_points_sympy if finite is not None else None}
    return BATCH_STATUS[res.outcome], answer, res.to_json()


def _sg_solve(model: Any, analysis: Analysis, timeout: float) -> tuple[str, dict, dict]:
    """``flexion sg solve``: the counts over C and R, whether all are simple, and phcpy's
    agreement (with ``check``)."""
    from pipeline.analyses.protocol import BATCH_STATUS, run
    from pipeline.analyses.sg_solve import SG_SOLVE, SolveOptions

    res = run(SG_SOLVE, model, SolveOptions(cross_check=analysis.check, timeout=timeout))
    return BATCH_STATUS[res.outcome], {"complex_count": res.complex_count,
                                       "real_count": res.real_count,
                                       "all_simple": res.all_simple,
                                       "agree": res.agree}, res.to_json()


def _sg_singularity(model: Any, analysis: Analysis, timeout: float) -> tuple[str, dict, dict]:
    """``flexion sg singularity``: singular or not, the two ranks, the surface's degree."""
    from pipeline.analyses.protocol import BATCH_STATUS, run
    from pipeline.analyses.sg_singularity import SG_SINGULARITY, SingularityOptions

    res = run(SG_SINGULARITY, model, SingularityOptions(timeout=timeout))
    return BATCH_STATUS[res.outcome], {"singular": res.singular, "line_rank": res.line_rank,
                                       "study_jacobian_rank": res.study_rank,
                                       "surface_degree": res.surface_degree,
                                       "architecturally_singular":
                                           res.architecturally_singular}, res.to_json()


def _published(data: dict[str, Any], analysis: Analysis) -> dict[str, Any] | None:
    """The definition's published values for the analysis, without the citation: its
    ``[expect_hierarchy]`` table for the hierarchy, ``[expect_solve]`` for ``sg-solve``, its
    ``[expect]`` table otherwise."""
    key = {"hierarchy": "expect_hierarchy", "sg-solve": "expect_solve"}.get(analysis.kind,
                                                                             "expect")
    expect = data.get(key)
    if not isinstance(expect, dict):
        return None
    return {k: v for k, v in expect.items() if k != "source"}


RUNNERS = {"order": _order, "infinitesimal": _infinitesimal, "shakiness": _shakiness,
           "linkage": _linkage, "hierarchy": _hierarchy, "sg-solve": _sg_solve,
           "sg-singularity": _sg_singularity}


def run_case(case: Case, analysis: Analysis, timeout: float) -> dict[str, Any]:
    """The row of the store for ``case`` under ``analysis`` (keys as
    :data:`pipeline.batch.store.COLUMNS` minus the bookkeeping ones)."""
    import socket

    from pipeline import __version__
    from pipeline.api import from_dict

    started = time.perf_counter()
    row: dict[str, Any] = {"case_id": case.case_id, "analysis": analysis.key,
                           "input_hash": case.input_hash(analysis, timeout),
                           "flexion_version": __version__, "cas_versions": [], "answer": {},
                           "evidence": None, "error": "", "worker": socket.gethostname(),
                           "input": case.data, "published": _published(case.data, analysis)}
    try:
        model = from_dict(case.data, case.case_id)
        status, answer, evidence = RUNNERS[analysis.kind](model, analysis, timeout)
        row.update(status=status, answer=answer, evidence=evidence,
                   cas_versions=sorted(_backends(evidence)))
    except DefinitionError as e:
        row.update(status="bad-input", error=str(e))
    except CasError as e:
        row.update(status="cas-error", error=str(e))
    except Exception as e:  # noqa: BLE001 - the batch goes on; the row keeps the traceback
        row.update(status="error", error=f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=8)}")
    row["seconds"] = time.perf_counter() - started
    return row
