"""Singular script for the shakiness levels V_1 ⊃ V_2 ⊃ ... of a framework whose free
coordinates are the variables (``m2scripts/flexion_shakiness.lib``).

The script holds the constraint functions and the point X as printed by the system (generated
names ``z1..zm``, coefficients from parsed numbers), and calls ``shakinessLevels`` of the
library with the generic rank r and the number of levels.  It prints tagged lines
(``parse_levels`` reads them back; the procedure's header in the library is the reference):

- ``above n``: the number of nonzero (r+1) x (r+1) minors of the Jacobian, when asked (the
  proof that r is the generic rank when the random point's rank does not reach the bound);
- ``factor e v text``: each irreducible factor of the greatest common divisor of the r x r
  minors, its exponent e and v = 1 if it vanishes at X;
- ``residual d v``: the dimension of the rest of V_1 (the zero set of the minors divided by
  that divisor) and v = 1 if X lies on it;
- per level k: ``k:generators``, ``k:dimension`` (of V_k in affine space over C, -1 if
  empty), ``k:point on jr ld nr`` (``levelAtPoint``), ``k:ms`` (milliseconds since the start;
  a level counts once this line is printed); the loop stops after the level where X is
  decided (not on it, or not on the next) unless all levels are asked for;
- ``stable k``: level k would add no generator (V_k = V_(k-1), and so every later level).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from pipeline.backends.runner import CasOutput, CasTimeout, parse_tags, reads_cas_output
from pipeline.backends.singular import (
    NAME,
    ideal_text,
    library_line,
    ring_lines,
    run,
    singular_version,
)
from pipeline.backends.transcript import taped
from pipeline.systems.polysystem import PolySystem



@dataclass(frozen=True)
class LevelData:
    """One level as the script printed it (``levelAtPoint`` for the point data) and the
    seconds it took (from the ``ms`` lines of it and of the level before)."""

    level: int
    generators: int
    dimension: int
    contains_point: bool
    jacobian_rank: int
    local_dimension: int
    next_rank: int
    seconds: float


@dataclass(frozen=True)
class LevelsData:
    """Everything the script printed: ``factors`` as (exponent, vanishes at X, text in
    z1..zm), ``residual`` as (dimension, contains X) or None when the divisor is constant."""

    factors: tuple[tuple[int, bool, str], ...]
    residual: tuple[int, bool] | None
    levels: tuple[LevelData, ...]
    above: int | None
    stable: int | None
    seconds: float
    version: str
    timed_out: str = ""


def levels_script(system: PolySystem, rank: int, point_rank: int, max_level: int,
                  check_above: bool, all_levels: bool) -> str:
    """The script for the constraints of ``system`` (its equations before the slice); it
    stops after the first level that does not contain X or whose ranks at X show X off the
    next one (the rank with the gradients appended reaching ``point_rank``), unless
    ``all_levels``."""
    constraints = system.equation_texts()[:system.constraint_count]
    return (library_line("flexion_shakiness.lib")
            + ring_lines("R", ",".join(system.unknown_names()), system.field)
            + f"ideal C = {ideal_text(constraints)};\n"
            + f"ideal pt = {ideal_text(system.point_texts())};\n"
            + f"shakinessLevels(C, pt, {int(rank)}, {int(point_rank)}, {int(max_level)}, "
              f"{int(bool(check_above))}, {int(bool(all_levels))});\n")


def parse_levels(out: CasOutput) -> LevelsData:
    """The data of a run (module docstring); of a run stopped by its time limit, the levels
    it finished."""
    factors = []
    for line in out.tags.get("factor", []):
        e, v, text = line.split(" ", 2)
        factors.append((int(e), v == "1", text))
    residual = None
    if "residual" in out.tags:
        d, v = out.one("residual").split()
        residual = (int(d), v == "1")
    levels = []
    k, previous_ms = 1, 0
    while f"{k}:ms" in out.tags:
        on, jr, ld, nr = (int(x) for x in out.one(f"{k}:point").split())
        ms = out.integer(f"{k}:ms")
        levels.append(LevelData(k, out.integer(f"{k}:generators"), out.integer(f"{k}:dimension"),
                                on == 1, jr, ld, nr, (ms - previous_ms) / 1000))
        k, previous_ms = k + 1, ms
    above = out.integer("above") if "above" in out.tags else None
    stable = out.integer("stable") if "stable" in out.tags else None
    return LevelsData(tuple(factors), residual, tuple(levels), above, stable, out.seconds,
                      singular_version(out))


@taped("singular_shakiness.shakiness_levels_data")
@reads_cas_output(NAME)
def shakiness_levels_data(system: PolySystem, rank: int, point_rank: int, max_level: int,
                          check_above: bool, all_levels: bool, timeout: float) -> LevelsData:
    """Run the script (module docstring).  A run stopped by its time limit after V_1 gives
    the levels it finished, with ``timed_out`` set; before V_1 it raises the time-out."""
    try:
        return parse_levels(run(levels_script(system, rank, point_rank, max_level, check_above, all_levels),
                                timeout))
    except CasTimeout as e:
        tags = parse_tags(e.output)
        if "1:ms" not in tags:
            raise
        data = parse_levels(CasOutput(tags, e.output, timeout, NAME))
        return replace(data, timed_out=str(e))
