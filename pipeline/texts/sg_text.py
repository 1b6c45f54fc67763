"""The text reports of ``flexion sg solve`` (:class:`~pipeline.platforms.kinematics.DirectKinematics`)
and ``flexion sg singularity`` (:class:`~pipeline.platforms.singularity.PoseSingularity`)."""

from __future__ import annotations

from pipeline.platforms.kinematics import DirectKinematics
from pipeline.platforms.singularity import PoseSingularity


def direct_kinematics_text(res: DirectKinematics) -> str:
    """The counts, one line per real pose (rotation angle, axis, translation, residual) and
    the evidence."""
    import math

    lines = [f"{res.name}  ({res.file})"]
    if res.complex_count is not None:
        lines.append(f"  realizations: {res.complex_count} over C, {res.real_count} real "
                     f"(msolve over Q, exact; {res.seconds:.2f} s, {res.backend})")
    for k, p in enumerate(res.poses, 1):
        e0 = max(-1.0, min(1.0, abs(p.study[0])))
        angle = math.degrees(2 * math.acos(e0))
        t = ", ".join(f"{x:.6g}" for x in p.translation)
        lines.append(f"  pose {k:>2}: rotation {angle:8.3f} deg, translation ({t}); leg "
                     f"residual {p.leg_residual:.1e}, box width {p.box_width:.1e}")
    lines += [f"  {line}" for line in res.evidence]
    verdict = {"ok": "counted", "undecided": "not decided", "failed": "failed"}[res.outcome]
    lines.append(f"=> {verdict}: {res.message}")
    return "\n".join(lines)


def singularity_text(res: PoseSingularity) -> str:
    """Singular or not, the ranks, the infinitesimal motions, the surface and the
    architecture."""
    lines = [f"{res.name}  ({res.file})",
             f"  pose: {'SINGULAR' if res.singular else 'regular'} (leg lines rank "
             f"{res.line_rank} of 6; Study Jacobian rank {res.study_rank} of 8)"]
    for v in res.motions:
        lines.append(f"  infinitesimal motion with the legs locked: omega = ({', '.join(v[:3])}), "
                     f"v = ({', '.join(v[3:])})")
    surface = res.surface if len(res.surface) <= 300 else res.surface[:300] + " ..."
    lines.append(f"  singularity surface of this orientation (degree {res.surface_degree} in "
                 f"t): {surface} = 0")
    arch = {True: "yes", False: "no", None: "not decided"}[res.architecturally_singular]
    lines.append(f"  architecturally singular: {arch}")
    lines += [f"  {line}" for line in res.evidence]
    verdict = {"ok": "decided", "disagree": "DISAGREE", "undecided": "not decided"}[res.outcome]
    lines.append(f"=> {verdict}: the pose is {'singular' if res.singular else 'regular'}")
    return "\n".join(lines)
