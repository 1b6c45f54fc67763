"""Macaulay2 back-end of the 3-RPR cross-check: the points of a finite level of the shakiness
hierarchy counted again, apart from Singular (``rprLevelIdeal`` and ``rprFinitePoints`` of
``m2scripts/Flexion.m2``: another construction of the level's ideal, another Gröbner engine,
an eliminant of another linear form (q0 + 3 q2 + 16 q3 first, where Singular tries q2) and
its own Sturm sequence for the real roots).

The driver prints ``@@chart1 d n r`` and ``@@chart0 d n r`` (``finitePoints`` of each chart).
The design's numbers are printed from the parsed rationals; no text of a file enters the
script.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from pipeline.backends.macaulay2 import NAME, load_package_line
from pipeline.backends.runner import reads_cas_output, run_script


@dataclass(frozen=True)
class ChartCount:
    """``finitePoints`` of one chart: dimension (-1 empty), distinct points and real points
    (-1: not counted)."""

    dimension: int
    points: int
    real_points: int


@dataclass(frozen=True)
class IndependentCount:
    """The points of V_level off the line q0 = q1 = 0 by Macaulay2, both charts together
    (``None`` when a chart is not finite or its real points were not counted)."""

    level: int
    charts: tuple[ChartCount, ...]   # chart q1 = 1, chart q1 = 0 (q0 = 1); () with error
    seconds: float
    version: str
    error: str = ""                  # why there is no count (not installed, time-out, ...)

    @property
    def finite(self) -> bool:
        return bool(self.charts) and all(c.dimension <= 0 for c in self.charts)

    @property
    def points(self) -> int | None:
        return sum(c.points for c in self.charts) if self.finite else None

    @property
    def real_points(self) -> int | None:
        if not self.finite or any(c.real_points < 0 for c in self.charts):
            return None
        return sum(c.real_points for c in self.charts)

    def to_json(self) -> dict:
        return {"level": self.level, "points": self.points, "real_points": self.real_points,
                "charts": [{"dimension": c.dimension, "points": c.points,
                            "real_points": c.real_points} for c in self.charts],
                "seconds": round(self.seconds, 3), "backend": self.version,
                "error": self.error}


def _number(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"({x.numerator}/{x.denominator})"


def finite_points_script(design: list[list[Fraction]], level: int) -> str:
    """The driver: ``design[i] = [A_i, B_i, a_i, b_i]`` (rationals)."""
    rows = ", ".join("{" + ", ".join(_number(Fraction(x)) for x in row) + "}" for row in design)
    return ('<< "@@version " << version#"VERSION" << endl << flush;\n'
            + load_package_line()
            + f"D = matrix(QQ, {{{rows}}});\n"
            + f"H = rprFinitePoints rprLevelIdeal(D, {int(level)});\n"
            + 'for c in {"chart1", "chart0"} do << "@@" << c << " " << (H#c)#0 << " " '
              '<< (H#c)#1 << " " << (H#c)#2 << endl << flush;\n'
            + '<< "@@done" << endl << flush;\n')


@reads_cas_output(NAME)
def independent_finite_points(design: list[list[Fraction]], level: int,
                              timeout: float) -> IndependentCount:
    """The points and real points of V_level off the line (module docstring)."""
    out = run_script(NAME, ["M2", "--script"], finite_points_script(design, level), ".m2",
                     timeout)
    charts = []
    for name in ("chart1", "chart0"):
        d, n, r = (int(x) for x in out.one(name).split())
        charts.append(ChartCount(d, n, r))
    return IndependentCount(level, (charts[0], charts[1]), out.seconds,
                            f"Macaulay2 {out.one('version')}")
