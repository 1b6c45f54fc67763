"""The analysis ``linkage``: the local kinematic analysis of a lower-pair linkage at q = 0,
or of constraint equations h(q) = 0 at a point: the cones K^1 ⊃ K^2 ⊃ ..., δ_diff, δ_loc,
shakiness, rank strata and the singularity statements (seed 002; ``docs/background.md``,
"Linkages").

- prepare: the model, if it is a linkage or a constraint-equation file;
- compute: :func:`pipeline.kinematics.cones.linkage_analysis` or
  :func:`pipeline.kinematics.cspace.cspace_analysis` with their back-end calls recorded
  (:mod:`pipeline.analyses.replayed`): they decide as they compute (the cones of each order
  decide whether the next order and which rank strata are needed), so the raw output is the
  file's definition data and the transcript of Singular's answers;
- judge: the same function run again on the transcript, without Singular; the result is a
  :class:`~pipeline.kinematics.results.LinkageResult`;
- outcome: :attr:`LinkageResult.outcome` (``disagree`` when two routes contradict each
  other, ``failed`` for a back-end failure, ``undecided`` for a time-out or cones that did
  not stabilise).

>>> from pipeline.analyses.models import load
>>> from pipeline.analyses.protocol import run
>>> res = run(LINKAGE, load("data/linkages/planar_4bar.toml"), LinkageOptions(timeout=60))
>>> res.outcome, res.delta_diff, res.delta_loc
('ok', 2, 1)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pipeline.analyses.models import model_kind
from pipeline.analyses.protocol import Analysis, Options, option
from pipeline.analyses.replayed import replayed_compute, replayed_judge
from pipeline.kinematics import DEFAULT_MAX_ORDER
from pipeline.kinematics.results import LINKAGE_SCHEMA, LinkageResult
from pipeline.texts.text import linkage_text

MAX_ORDER = 20                 # the cones of order k have k n jet variables


def checked_order(order: int) -> int:
    """``order`` if it is an integer from 1 to :data:`MAX_ORDER` (the highest cone K^order)."""
    if isinstance(order, bool) or not isinstance(order, int) or not 1 <= order <= MAX_ORDER:
        raise ValueError(f"order: must be an integer from 1 to {MAX_ORDER} (the cones of order k "
                         f"have k jet variables per joint), got {order!r}")
    return order


@dataclass(frozen=True)
class LinkageOptions(Options):
    """The options of ``flexion linkage``."""

    order: int = option(DEFAULT_MAX_ORDER, "highest order of the cones K^k to compute "
                        f"(default {DEFAULT_MAX_ORDER})", metavar="K")

    def check(self) -> None:
        super().check()
        checked_order(self.order)


def prepare_linkage(model: Any, options: LinkageOptions) -> Any:
    """The model itself: :meth:`Analysis.accepts` has checked its kind."""
    return model


def analyse_linkage(model: Any, options: LinkageOptions) -> LinkageResult:
    """The kinematic analysis of ``model`` up to the cones of order ``options.order`` (the
    domain function that compute records and judge replays)."""
    if model_kind(model) == "constraints":
        from pipeline.kinematics.cspace import cspace_analysis

        return cspace_analysis(model, options.order, options.timeout)
    from pipeline.kinematics.cones import linkage_analysis

    return linkage_analysis(model, options.order, options.timeout)


LINKAGE = Analysis(
    name="linkage",
    help="local kinematic analysis of a lower-pair linkage at q = 0, or of constraint "
         "equations h(q) = 0 at a point: cones K^1, K^2, ..., delta_diff, delta_loc, "
         "shakiness, rank strata",
    kinds=("linkage", "constraints"),
    options=LinkageOptions, prepare=prepare_linkage,
    compute=replayed_compute(analyse_linkage),
    judge=replayed_judge(analyse_linkage, LinkageOptions), text=linkage_text,
    schema=LINKAGE_SCHEMA,
    file_help="linkage definition file or constraint-equation file (TOML)")
