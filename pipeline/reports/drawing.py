"""Pictures of a framework (``flexion draw``): the configuration X with its points, bars,
pinned points, derived points and the guidance curves of one point, and, when X is not
infinitesimally rigid, its nontrivial infinitesimal flexes as arrows.  Frameworks in space
are drawn in an oblique projection with depth cues (nearer: larger and darker).  matplotlib
with the Agg back-end (no display needed); the format follows the file's suffix (``.svg``,
``.png``, ``.pdf``).

The flexes are exact (:func:`pipeline.rigidity.infinitesimal.flexes_and_stresses`, a basis
orthogonal to the trivial motions), drawn to a common scale: the longest arrow is a quarter
of the picture's diagonal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pipeline.frameworks.model import Framework

SCHEMA = "flexion-draw/1"
FORMATS = (".svg", ".png", ".pdf")
MAX_FLEXES = 2            # flexes drawn (the first basis vectors); --json counts them all
ARROW_FRACTION = 0.25     # the longest arrow as a fraction of the picture's diagonal
VIEW = (math.radians(35), math.radians(25))   # azimuth and elevation of the 3-D view
GRID = 200                # grid points per axis for a guidance curve's contour
FLEX_COLOURS = ("tab:red", "tab:blue")


@dataclass
class Drawing:
    """What was drawn, for ``--json``."""

    file: str
    output: str
    dimension: int
    points: list[str]
    bars: int
    pinned: list[str]
    derived: list[str]
    guidance_curves: list[str] = field(default_factory=list)
    guidance_not_drawn: list[str] = field(default_factory=list)
    flexes: int = 0
    flexes_drawn: int = 0
    note: str = ""
    poses: int = 0                # 3-RPR designs: real poses drawn
    level: int | None = None      # 3-RPR designs: the finite level they are on
    subject: str = "framework"    # or "design" (a 3-RPR manipulator file) or "platform"
    cas_failed: bool = False      # a design's hierarchy did not finish (``note`` says why)

    def to_json(self) -> dict[str, Any]:
        from pipeline import __version__

        return {"schema": SCHEMA, "version": __version__, "file": self.file,
                "output": self.output, "dimension": self.dimension, "points": self.points,
                "bars": self.bars, "pinned": self.pinned, "derived": self.derived,
                "guidance_curves": self.guidance_curves,
                "guidance_not_drawn": self.guidance_not_drawn, "flexes": self.flexes,
                "flexes_drawn": self.flexes_drawn, "note": self.note, "poses": self.poses,
                "level": self.level, "subject": self.subject}


def suffix_problem(output: str | Path) -> str:
    """Why ``output`` cannot name a picture (its suffix is not one of :data:`FORMATS`), or
    ""."""
    suffix = Path(output).suffix
    if suffix.lower() in FORMATS:
        return ""
    return f"the picture's suffix must be one of {', '.join(FORMATS)}, got {suffix or 'none'!r}"


def _project(p: tuple[float, ...]) -> tuple[float, float, float]:
    """(x, y) on the picture and the depth (larger: farther) of a point; the identity with
    depth 0 in the plane."""
    if len(p) == 2:
        return p[0], p[1], 0.0
    az, el = VIEW
    x, y, z = p
    u = x * math.cos(az) - y * math.sin(az)
    w = x * math.sin(az) + y * math.cos(az)
    v = z * math.cos(el) - w * math.sin(el)
    depth = w * math.cos(el) + z * math.sin(el)
    return u, v, depth


def _flex_vectors(fw: Framework) -> tuple[int, list[dict[str, tuple[float, ...]]]]:
    """The number of nontrivial flexes and the first ones as point -> velocity (derived
    points by their weights)."""
    from pipeline.rigidity.infinitesimal import flexes_and_stresses
    from pipeline.rigidity.matrix import rigidity_matrix

    matrix = rigidity_matrix(fw)
    flexes = flexes_and_stresses(matrix).flexes
    d = fw.dimension
    out = []
    for v in flexes[:MAX_FLEXES]:
        vel = {p: tuple(fw.field.approx_value(v[d * i + k]) for k in range(d))
               for i, p in enumerate(matrix.points)}
        for name in fw.points:
            vel.setdefault(name, (0.0,) * d)           # pinned points do not move
        for name, weights in fw.derived.items():
            vel[name] = tuple(sum(float(w) * vel[u][k] for u, w in weights.items())
                              for k in range(d))
        out.append(vel)
    return len(flexes), out


def _single_point_equations(fw: Framework) -> dict[int, str]:
    """Guidance equations that involve the coordinates of one point (or derived point): index
    -> that point."""
    import re

    out = {}
    for k, (text, _) in enumerate(fw.equations):
        names = set(re.findall(r"\b[xyz]_([A-Za-z0-9_]+)\b", text))
        if len(names) == 1:
            out[k] = names.pop()
    return out


def draw_framework(fw: Framework, output: str | Path, show_flexes: bool = True) -> Drawing:
    """Draw ``fw`` at X into ``output`` (module docstring)."""
    import matplotlib.pyplot as plt

    out = Path(output)
    if suffix_problem(out):
        raise ValueError(f"output: {suffix_problem(out)}")
    fig, info = framework_figure(fw, show_flexes, str(out))
    metadata = {"Date": None} if out.suffix.lower() == ".svg" else None
    fig.savefig(out, bbox_inches="tight", metadata=metadata)
    plt.close(fig)
    return info


def framework_svg(fw: Framework, show_flexes: bool = True) -> str:
    """The drawing of :func:`draw_framework` as the text of an ``<svg>`` element (for a page
    that embeds it)."""
    import io

    import matplotlib.pyplot as plt

    fig, _ = framework_figure(fw, show_flexes, "")
    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    text = buf.getvalue()
    return text[text.index("<svg"):]


def framework_figure(fw: Framework, show_flexes: bool, output: str) -> tuple[Any, Drawing]:
    """The matplotlib figure of :func:`draw_framework` and what it shows (``output`` is
    only recorded in the :class:`Drawing`)."""
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.fonttype"] = "none"   # labels stay text in an SVG
    import matplotlib.pyplot as plt
    import numpy as np

    names = list(fw.points) + list(fw.derived)
    coords = {p: tuple(fw.field.approx_value(c) for c in fw.coordinates(p)) for p in names}
    proj = {p: _project(c) for p, c in coords.items()}
    pinned = list(fw.pinned or [])
    info = Drawing(str(fw.file), output, fw.dimension, list(fw.points), len(fw.bars), pinned,
                   list(fw.derived))
    xs = [proj[p][0] for p in names]
    ys = [proj[p][1] for p in names]
    span = max(max(xs) - min(xs), max(ys) - min(ys), 1e-9)
    depths = [proj[p][2] for p in names]
    near, far = min(depths), max(depths)

    def cue(p: str) -> float:  # 1 for the nearest point, 0.35 for the farthest
        return 1.0 if far - near < 1e-12 else 1.0 - 0.65 * (proj[p][2] - near) / (far - near)

    fig, ax = plt.subplots(figsize=(6, 6))
    for p, q in fw.bars:
        alpha = (cue(p) + cue(q)) / 2
        ax.plot([proj[p][0], proj[q][0]], [proj[p][1], proj[q][1]], color="0.2",
                alpha=alpha, linewidth=2, zorder=1)
    for p in names:
        x, y, _ = proj[p]
        c = cue(p)
        if p in pinned:
            ax.scatter([x], [y], marker="^", s=140 * c, color="black", zorder=3)
        elif p in fw.derived:
            ax.scatter([x], [y], s=60 * c, facecolor="white", edgecolor="black", zorder=3)
        else:
            ax.scatter([x], [y], s=70 * c, color="tab:green", alpha=c, zorder=3)
        ax.annotate(p, (x, y), textcoords="offset points", xytext=(6, 6), fontsize=10,
                    parse_math=False)
    if fw.dimension == 2 and fw.equations:
        _guidance(fw, ax, info, coords, xs, ys, span, np)
    elif fw.equations:
        info.guidance_not_drawn = [text for text, _ in fw.equations]
    if show_flexes:
        _flex_arrows(fw, ax, info, proj, xs, ys, span)
    if ax.get_legend_handles_labels()[0]:   # flexes or guidance curves
        ax.legend(loc="best", fontsize=9)
    pad = 0.15 * max(max(xs) - min(xs), max(ys) - min(ys), 1e-9)
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_aspect("equal")
    title = fw.name if fw.dimension == 2 else f"{fw.name} (oblique view; nearer is darker)"
    ax.set_title(title, fontsize=10, parse_math=False)  # a name is text, not markup
    ax.set_xticks([])
    ax.set_yticks([])
    return fig, info


def _flex_arrows(fw: Framework, ax: Any, info: Drawing, proj: dict, xs: list, ys: list,
                 span: float) -> None:
    """The first flexes as arrows to a common scale (module docstring); the arrow tips are
    added to ``xs``, ``ys`` so that the picture holds them."""
    info.flexes, vectors = _flex_vectors(fw)
    lengths = [math.hypot(*_project(v)[:2]) if len(v) == 3 else math.hypot(*v)
               for vel in vectors for v in vel.values()]
    longest = max(lengths, default=0.0)
    scale = ARROW_FRACTION * span * math.sqrt(2) / longest if longest else 0.0
    for j, vel in enumerate(vectors):
        for p, v in vel.items():
            dx, dy = (_project(v)[:2] if len(v) == 3 else v)
            if math.hypot(dx, dy) * scale > 1e-9 * span:
                tip = (proj[p][0] + scale * dx, proj[p][1] + scale * dy)
                ax.annotate("", xy=tip, xytext=(proj[p][0], proj[p][1]), zorder=4,
                            annotation_clip=False,
                            arrowprops={"arrowstyle": "->", "color": FLEX_COLOURS[j],
                                        "linewidth": 2})
                xs.append(tip[0])
                ys.append(tip[1])
        ax.plot([], [], color=FLEX_COLOURS[j], label=f"infinitesimal flex {j + 1}")
    info.flexes_drawn = len(vectors)
    if info.flexes > len(vectors):
        info.note = f"{info.flexes} nontrivial flexes; the first {len(vectors)} are drawn"


def _guidance(fw: Framework, ax: Any, info: Drawing, coords: dict, xs: list, ys: list,
              span: float, np: Any) -> None:
    """The curve of each guidance equation in one point's coordinates (a contour of the
    equation over the picture, the other points at X); the others are listed, not drawn."""
    from pipeline.algebra.expr import evaluate

    single = _single_point_equations(fw)
    pad = 0.15 * span
    gx, gy = np.meshgrid(np.linspace(min(xs) - pad, max(xs) + pad, GRID),
                         np.linspace(min(ys) - pad, max(ys) + pad, GRID))
    for k, (text, tree) in enumerate(fw.equations):
        p = single.get(k)
        if p is None:
            info.guidance_not_drawn.append(text)
            continue

        def leaf(n, p=p):
            if n[0] == "num":
                return float(n[1])
            if n[0] == "sqrt":
                return fw.field.approx_value(fw.radicals[n])
            axis, _, name = n[1].partition("_")
            return (gx, gy)["xy".index(axis)] if name == p else coords[name]["xy".index(axis)]

        values = evaluate(tree, leaf, lambda a, b: a / b)
        ax.contour(gx, gy, values, levels=[0], colors="tab:purple", linestyles="dashed",
                   linewidths=1, zorder=0)
        info.guidance_curves.append(text)
    if info.guidance_curves:
        ax.plot([], [], color="tab:purple", linestyle="dashed", label="guidance")
