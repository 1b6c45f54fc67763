"""``flexion draw DESIGN``: the real poses of a 3-RPR design's first finite level of the
shakiness hierarchy, one small picture per pose.

A pose (q0 : q1 : q2 : q3) places platform point m_i at R(phi) m_i + t (phi the rotation
angle, t the translation; ``docs/background.md``, "3-RPR manipulators"); each picture shows
the base triangle M1 M2 M3 (black), the platform triangle at the pose (green) and the three
legs M_i to the placed m_i (grey), with the angle and the leg lengths in its title.  By seed
001's theorem (the seed is a talk transcript, see ``docs/sources.md``) a real pose on V_k and
not on V_(k+1) has k + 1 coinciding realizations: for V_3 these are the poses of
third-order flexibility.  The poses come from :func:`pipeline.api.shakiness_hierarchy`
without the engine checks (``flexion rpr hierarchy`` runs those).
"""

from __future__ import annotations

import math
from pathlib import Path

from pipeline.manipulators.model import Manipulator
from pipeline.reports.drawing import Drawing, suffix_problem

COLUMNS = 4              # pictures per row
MAX_POSES = 32           # a finite level has at most 32 points off the line for a generic design


def _placed(man: Manipulator, angle_degrees: float,
            translation: tuple[float, float]) -> list[tuple[float, float]]:
    phi = math.radians(angle_degrees)
    c, s = math.cos(phi), math.sin(phi)
    out = []
    for a, b in man.platform:
        x, y = man.field.approx_value(a), man.field.approx_value(b)
        out.append((c * x - s * y + translation[0], s * x + c * y + translation[1]))
    return out


def draw_rpr_poses(man: Manipulator, output: str | Path, levels: int = 3,
                   timeout: float = 600.0) -> Drawing:
    """Draw the real poses of the first finite level among V_1 .. V_levels into ``output``
    (module docstring); with none (no finite level, or no real point) the design alone."""
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.fonttype"] = "none"
    import matplotlib.pyplot as plt

    from pipeline.api import shakiness_hierarchy

    out = Path(output)
    if suffix_problem(out):
        raise ValueError(f"output: {suffix_problem(out)}")
    res = shakiness_hierarchy(man, levels, timeout, check_poses=False)
    finite = res.first_finite
    poses = [p for part in (finite.parts if finite else []) for p in part.poses][:MAX_POSES]
    info = Drawing(str(man.file), str(out), 2, ["M1", "M2", "M3", "m1", "m2", "m3"], 3, [], [],
                   subject="design")
    info.poses = len(poses)
    info.level = finite.level if finite else None
    if res.status != "ok":
        info.note = f"hierarchy: {res.status}: {res.error}"
        info.cas_failed = True
    elif finite is None:
        info.note = f"no finite level among V_1 .. V_{levels}: {res.stopped}"
    base = [(man.field.approx_value(x), man.field.approx_value(y)) for x, y in man.base]
    panels = max(len(poses), 1)
    cols = min(COLUMNS, panels)
    rows = math.ceil(panels / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    for k, ax in enumerate(axes.flat):
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        if k >= panels:
            ax.axis("off")
            continue
        pose = poses[k] if poses else None
        ax.fill(*zip(*base), facecolor="0.85", edgecolor="black", lw=1.2)
        for i, (x, y) in enumerate(base):
            ax.annotate(f"M{i + 1}", (x, y), fontsize=7, xytext=(3, -9),
                        textcoords="offset points")
        if pose is None:
            ax.set_title(f"{man.name}\n{info.note or 'no real pose'}", fontsize=7,
                         parse_math=False)  # a name is text, not markup
            continue
        placed = _placed(man, pose.angle_degrees, pose.translation)
        for (bx, by), (px, py) in zip(base, placed):
            ax.plot([bx, px], [by, py], color="0.45", lw=1, ls="--")
        ax.fill(*zip(*placed), facecolor="tab:green", alpha=0.35, edgecolor="tab:green",
                lw=1.5)
        ax.scatter(*zip(*placed), color="tab:green", s=12, zorder=3)
        ax.set_title(f"V_{finite.level} pose {k + 1}: {pose.angle_degrees:+.2f}°\n"
                     f"legs {pose.legs[0]:.3f}, {pose.legs[1]:.3f}, {pose.legs[2]:.3f}",
                     fontsize=7)
    if poses:
        fig.suptitle(f"{man.name}: the {len(poses)} real poses of V_{finite.level} "
                     f"({finite.level + 1} coinciding realizations where not on "
                     f"V_{finite.level + 1})", fontsize=9, parse_math=False)
    fig.tight_layout()
    fig.savefig(out, bbox_inches="tight")
    plt.close(fig)
    return info
