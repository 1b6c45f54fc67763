"""The numeric method's evidence as a picture: the radius of the cluster of perturbed solutions
around X against the perturbation size eps, log-log, per seed, with the fitted exponent.

A mu-fold isolated solution splits under a perturbation of size eps into mu solutions at
distance about eps^(1/mu) (Puiseux); the numeric method counts the cluster whose radius
shrinks with eps and is separated from the next endpoint by a gap (``docs/background.md``,
"Numerical methods").  The plot shows, per seed, the cluster radius d_k (filled) and the
distance of the next endpoint d_(k+1) (hollow) at each eps, the fitted line radius ~ eps^p,
and the slope 1/k of a k-fold point for reference.  Input is the JSON form (``perturbation``
of the method's ``--json``), so a stored batch row can be drawn as well (the HTML report embeds
:func:`perturbation_figure`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

MARKERS = ("o", "s", "^", "D")


def perturbation_figure(perturbation: dict[str, Any], title: str = "") -> Any:
    """A matplotlib figure of ``perturbation`` ({"runs": [...], "exponents": {...}})."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 3.6))
    seeds = sorted({r["seed"] for r in perturbation["runs"]})
    for i, seed in enumerate(seeds):
        runs = sorted((r for r in perturbation["runs"] if r["seed"] == seed),
                      key=lambda r: r["eps"])
        colour = f"C{i}"
        pts = [(r["eps"], r["radius"]) for r in runs if r["radius"]]
        nxt = [(r["eps"], r["next_distance"]) for r in runs if r["next_distance"]]
        count = next((r["count"] for r in runs if r["count"]), None)
        p = perturbation["exponents"].get(str(seed))
        if pts:
            label = f"seed {seed}: cluster of {count}" + (f", radius ~ eps^{p:.3f}" if p else "")
            ax.loglog(*zip(*pts), MARKERS[i % len(MARKERS)], color=colour, label=label)
            if p:
                e0, r0 = pts[-1]
                xs = [q[0] for q in pts]
                ax.loglog(xs, [r0 * (x / e0) ** p for x in xs], "-", color=colour, lw=1)
            if count:
                e0, r0 = pts[-1]
                xs = [q[0] for q in pts]
                ax.loglog(xs, [r0 * (x / e0) ** (1 / count) for x in xs], ":", color="0.5",
                          lw=1)
        if nxt:
            ax.loglog(*zip(*nxt), MARKERS[i % len(MARKERS)], mfc="none", color=colour,
                      label=f"seed {seed}: next endpoint")
    ax.set_xlabel("perturbation eps")
    ax.set_ylabel("distance to X / rx")
    ax.set_title((title or "numeric method: perturbation count")
                 + "\n(lines: fitted radius ~ eps^p; dotted: slope 1/k of a k-fold point)",
                 fontsize=8, parse_math=False)  # the title holds the file's name: text
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def perturbation_plot(perturbation: dict[str, Any], output: str | Path, title: str = "") -> None:
    """Write the figure to ``output`` (the format follows the suffix)."""
    import matplotlib.pyplot as plt

    fig = perturbation_figure(perturbation, title)
    fig.savefig(output, bbox_inches="tight")
    plt.close(fig)
