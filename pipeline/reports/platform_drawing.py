"""``flexion draw PLATFORM``: the singularity surface of a Stewart–Gough platform's
orientation, drawn through its pose (``docs/background.md``, "Singularities of a
Stewart–Gough platform").

With the pose's rotation fixed, the translations t at which the platform is singular are
the zeros of one polynomial in t (:func:`pipeline.platforms.singularity.orientation_surface`;
a cubic surface for a general platform).  The picture shows two sections of that surface
through the pose's translation t*: the plane z = t*_z (axes x, y) and the plane y = t*_y
(axes x, z), each as the zero curve of the polynomial on a grid around t*, with t* marked
(red when the pose is singular, that is on the curve, green when it is regular).  The
polynomial is exact; the curves are its zero level drawn by matplotlib from values on a
300 x 300 grid in doubles.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pipeline.platforms.model import StewartGough
from pipeline.reports.drawing import Drawing, suffix_problem

GRID = 300


def _evaluator(ring: Any, p: Any, field: Any):
    """``p`` (a polynomial in t1, t2, t3 over the field) as a function of numpy arrays."""
    terms = []
    for mono, c in ring.reduce(p).monomials.items():
        exps = [0, 0, 0]
        coefficient = float(c)
        for k, e in mono:
            if k == 0:
                coefficient *= field.approx ** e if not field.is_rational else 1.0
            else:
                exps[k - 1] = e
        terms.append((coefficient, exps))

    def value(x, y, z):
        return sum(c * x ** a * y ** b * z ** d for c, (a, b, d) in terms)
    return value


def draw_platform_surface(sg: StewartGough, output: str | Path) -> Drawing:
    """Draw the two sections of the module docstring into ``output`` (svg, png or pdf)."""
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.fonttype"] = "none"
    import matplotlib.pyplot as plt
    import numpy as np

    from pipeline.algebra.poly import Poly
    from pipeline.platforms.singularity import degree_in_translation, line_rank, \
        orientation_surface
    from pipeline.platforms.study import moved_point

    out = Path(output)
    if suffix_problem(out):
        raise ValueError(f"output: {suffix_problem(out)}")
    ring, surface = orientation_surface(sg)
    f = _evaluator(ring, surface, sg.field)
    t = [sg.field.approx_value(x) for x in moved_point(sg.study, (Poly(1),) * 3, sg.field)]
    points = [[sg.field.approx_value(c) for c in b] for b in sg.base]
    span = 1.5 * max(1.0, max(abs(v) for b in points for v in b))
    singular = line_rank(sg) < 6
    fig, axes = plt.subplots(1, 2, figsize=(10, 5))
    for ax, (i, j, fixed) in zip(axes, ((0, 1, 2), (0, 2, 1))):
        u = np.linspace(t[i] - span, t[i] + span, GRID)
        v = np.linspace(t[j] - span, t[j] + span, GRID)
        U, V = np.meshgrid(u, v)
        args = [None, None, None]
        args[i], args[j], args[fixed] = U, V, np.full_like(U, t[fixed])
        values = f(*args)
        if np.any(values != 0):
            ax.contour(U, V, values, levels=[0.0], colors="tab:blue")
        ax.plot([t[i]], [t[j]], "o", color="tab:red" if singular else "tab:green")
        names = "xyz"
        ax.set_xlabel(f"t{names[i]}")
        ax.set_ylabel(f"t{names[j]}")
        ax.set_title(f"section t{names[fixed]} = {t[fixed]:.4g}")
        ax.set_aspect("equal")
    degree = degree_in_translation(surface)
    fig.suptitle(f"{sg.name}: singular translations of the pose's orientation (degree "
                 f"{degree}); pose {'singular' if singular else 'regular'}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    names = [f"B{k + 1}" for k in range(6)] + [f"P{k + 1}" for k in range(6)]
    info = Drawing(str(sg.file), str(out), 3, names, 6, [], [], subject="platform")
    info.note = (f"singularity surface of degree {degree} in t; the pose is "
                 f"{'singular' if singular else 'regular'}")
    return info
