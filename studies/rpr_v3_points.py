"""All points of the first finite level of a 3-RPR design's shakiness hierarchy, real and
complex, for the data file of a design (``data/manipulators/*.points.csv``).

The hierarchy (``flexion rpr hierarchy``, checks off) gives per chart the eliminant g of the
separating form u and the shape basis q_j = f_j(u).  Here every root of g is enclosed by
Arb (python-flint ``fmpz_poly.complex_roots``: certified balls, a real root with imaginary
part exactly 0) at 256 bits and mapped through the shape basis in ball arithmetic, so each
printed digit is certified; a point is real exactly when its root is.  The hierarchy's two
exact counts (Singular's nrroots, sympy's isolation) must agree, and this third count must
equal them, or the script stops with status 1.

Run by hand::

    .venv/bin/python studies/rpr_v3_points.py DESIGN.toml [--out DESIGN.points.csv]

The CSV has one row per point: chart, real (1/0), then q0, q1, q2, q3 as real and imaginary
parts with 30 significant digits, in the chart's normalisation (q1 = 1, or q0 = 1 with
q1 = 0).
"""

from __future__ import annotations

import argparse
import csv
import sys
from fractions import Fraction
from math import lcm
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

import flint  # noqa: E402

from pipeline.api import load, shakiness_hierarchy  # noqa: E402

DIGITS = 30


def _horner(coeffs: list[Fraction], x: flint.acb) -> flint.acb:
    v = flint.acb(0)
    for c in reversed(coeffs):
        v = v * x + flint.acb(flint.fmpq(c.numerator, c.denominator))
    return v


def _text(x: flint.arb) -> str:
    return x.str(DIGITS, radius=False)


def design_points(path: str) -> tuple[list[dict], int, int]:
    """(rows, the hierarchy's real count, the level) for the first finite level (exit with a
    message when there is none or the hierarchy's two counts differ)."""
    res = shakiness_hierarchy(load(path), 3, 600, check_poses=False)
    finite = res.first_finite
    if finite is None:
        raise SystemExit(f"{path}: no finite level among V_1 .. V_3 ({res.stopped})")
    flint.ctx.prec = 256
    rows = []
    for part in finite.parts:
        d = part.data
        den = lcm(*(c.denominator for c in d.eliminant))
        g = flint.fmpz_poly([int(c * den) for c in d.eliminant])
        for root, mult in g.complex_roots():
            if mult != 1:
                raise SystemExit(f"{path}: the eliminant is not squarefree")
            q = [_horner(list(f), root) for f in d.shape]
            real = root.imag == 0
            rows.append({"chart": "q1=1" if d.chart == 1 else "q0=1,q1=0",
                         "real": int(real),
                         **{f"q{j}_re": _text(q[j].real) for j in range(4)},
                         **{f"q{j}_im": "0" if real else _text(q[j].imag) for j in range(4)}})
    if finite.real_points is None or finite.real_points != finite.real_points_sympy:
        raise SystemExit(f"{path}: the hierarchy's exact counts are {finite.real_points} "
                         f"(nrroots) and {finite.real_points_sympy} (sympy)")
    return rows, finite.real_points, finite.level


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("design")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    rows, counted, level = design_points(args.design)
    real = sum(r["real"] for r in rows)
    out = Path(args.out or Path(args.design).with_suffix(".points.csv"))
    keys = ["chart", "real"] + [f"q{j}_{p}" for j in range(4) for p in ("re", "im")]
    with out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        w.writerows(rows)
    print(f"{args.design}: V_{level} has {len(rows)} points off the line, {real} real "
          f"(Arb); the hierarchy's exact count {counted}; written to {out}")
    return 0 if real == counted else 1


if __name__ == "__main__":
    sys.exit(main())
