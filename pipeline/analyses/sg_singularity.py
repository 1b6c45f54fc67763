"""The analysis ``sg singularity``: is the pose of a Stewart–Gough platform singular, how the
platform moves there with its legs locked, the singularity surface of the pose's orientation,
and whether the design is singular at every pose (``docs/background.md``, "Singularities of
a Stewart–Gough platform"; :mod:`pipeline.platforms.singularity`).

- prepare: the design, which must have a pose (exact coordinates);
- compute: exact linear algebra over the field of the coordinates: the rank and kernel of the
  6 x 6 matrix of the leg lines, the rank of the 8 x 8 Jacobian of the system in Study
  parameters (an independent formulation), the determinant with the translation symbolic,
  and the architectural test (within the time limit); the raw output holds these as text;
- judge: the typed :class:`~pipeline.platforms.singularity.PoseSingularity`; the two ranks
  and the surface at the pose's translation must say the same (rank 6 exactly when rank 8,
  exactly when the pose is off the surface), else the outcome is ``disagree``; ``undecided`` when the architectural test
  ran out of time.

>>> from pipeline.analyses.models import load
>>> from pipeline.analyses.protocol import run
>>> res = run(SG_SINGULARITY, load("data/platforms/legs_meeting_an_axis.toml"),
...           SingularityOptions())
>>> res.outcome, res.singular, res.line_rank, res.study_rank, res.motions
('ok', True, 5, 7, [['0', '0', '1', '0', '0', '0']])
>>> res.surface_degree, res.architecturally_singular    # a cubic surface (Mayer St-Onge, Gosselin)
(3, False)
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from pipeline.analyses.protocol import Analysis, Options, option, plain
from pipeline.errors import DefinitionError
from pipeline.platforms.singularity import SINGULARITY_SCHEMA, PoseSingularity
from pipeline.texts.sg_text import singularity_text

@dataclass(frozen=True)
class SingularityOptions(Options):
    """The options of ``flexion sg singularity``: the time limit of the architectural test
    (the other parts are exact linear algebra of fixed size)."""

    timeout: float = option(120.0, "wall-clock limit of the test for architectural "
                                   "singularity, in seconds (default 120)", metavar="S")


def prepare_singularity(model: Any, options: SingularityOptions) -> Any:
    """The design, if it has a pose."""
    if model.study is None:
        raise DefinitionError(model.file, "quaternion", "missing: the singularity analysis is "
                              "that of a pose (quaternion and translation, or study)")
    return model


def compute_singularity(sg: Any, options: SingularityOptions) -> dict[str, Any]:
    """The exact computations of the module docstring, as plain data."""
    from pipeline.platforms import singularity as s

    start = time.perf_counter()
    fmt = lambda x: sg.field.reduce(x).format(["a"])  # noqa: E731
    rank, kernel = s.line_rank_and_motions(sg)
    motions = [[fmt(x) for x in v] for v in kernel]
    study_rank = s.study_jacobian_rank(sg)
    ring, surface = s.orientation_surface(sg)
    from pipeline.algebra.poly import Poly
    from pipeline.platforms.study import moved_point

    t = moved_point(sg.study, (Poly(1),) * 3, sg.field)    # the pose's translation
    on_surface = ring.evaluate(surface, list(t)).is_zero()
    try:
        value, reason = s.architecturally_singular(sg, time.monotonic() + options.timeout,
                                                   surface)
    except s.ArchitectureUndecided as e:
        value, reason = None, f"not decided: {e}"
    return plain({"file": sg.file, "name": sg.name, "field": sg.field.describe(),
                  "line_rank": rank, "motions": motions, "study_rank": study_rank,
                  "surface": s.surface_text(ring, surface),
                  "surface_degree": s.degree_in_translation(surface),
                  "pose_on_surface": on_surface,
                  "architectural": [value, reason], "seconds": time.perf_counter() - start})


def judge_singularity(raw: dict[str, Any]) -> PoseSingularity:
    """The typed result of a raw output of :func:`compute_singularity` (pure)."""
    value, reason = raw["architectural"]
    res = PoseSingularity(raw["file"], raw["name"], raw["field"], raw["line_rank"],
                          raw["study_rank"], raw["motions"], raw["surface"],
                          raw["surface_degree"], raw["pose_on_surface"], value, reason,
                          raw["seconds"])
    res.evidence.append(f"leg lines (Plücker coordinates): rank {res.line_rank} of 6"
                        + (f", {len(res.motions)} infinitesimal motion(s) with the legs locked"
                           if res.motions else ""))
    res.evidence.append(f"Jacobian of the 8 equations in Study parameters: rank "
                        f"{res.study_rank} of 8")
    res.evidence.append(f"the pose's translation {'lies' if res.pose_on_surface else 'does not lie'}"
                        " on the singularity surface of its orientation")
    if not res.agree:
        say = lambda singular: "singular" if singular else "regular"  # noqa: E731
        res.evidence.append(f"DISAGREE: the leg lines say {say(res.line_rank < 6)}, the Study "
                            f"Jacobian {say(res.study_rank < 8)}, the surface "
                            f"{say(res.pose_on_surface)}")
    res.evidence.append(f"the surface has degree {res.surface_degree} in t (a general "
                        "platform's is a cubic: Mayer St-Onge and Gosselin 2000)")
    res.evidence.append("architecture: " + reason)
    return res


SG_SINGULARITY = Analysis(
    name="singularity", command="sg singularity",
    help="is the pose singular (rank of the six leg lines, checked by the Study Jacobian), "
         "the platform's infinitesimal motion there, the singularity surface of the pose's "
         "orientation, and whether the design is singular at every pose",
    kinds=("platform",),
    options=SingularityOptions, prepare=prepare_singularity, compute=compute_singularity,
    judge=judge_singularity, text=singularity_text, schema=SINGULARITY_SCHEMA,
    file_help="Stewart-Gough platform file with a pose (TOML)")
