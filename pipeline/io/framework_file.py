"""Reading and validating framework definition files (TOML).

The format is a contract with users (docs/files.md).  Every problem raises a
:class:`~pipeline.errors.DefinitionError` naming the file, the field and the problem; nothing
is sent to a computer algebra system before a file is valid.

Rule for numbers: coordinates are exact.  TOML integers, strings with integers, fractions
(``"3/7"``), decimal literals (``"0.25"`` is exactly 1/4) and radicals (``"sqrt(2)/2"``) are
accepted; TOML floats (``0.5`` without quotes) are rejected, since a binary float is not the
number its author meant.  The one exception: a file with ``accuracy = "1e-9"`` declares its
coordinates approximate (known to within that absolute error); then TOML floats are taken
as the decimal they print as, and only numerical methods run on it.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from typing import Any

from pipeline.algebra.expr import Node, parse, sqrt_nodes
from pipeline.algebra.numberfield import radical_field
from pipeline.algebra.poly import Poly
from pipeline.errors import DefinitionError, ExpressionError
from pipeline.frameworks.model import Framework
from pipeline.io.expectation import (
    read_classical_expectation,
    read_expectation,
    read_rigidity_expectation,
)
from pipeline.io.values import (
    check_header,
    coordinate_tree,
    field_value,
    is_name,
    plain_data,
    polynomial_tree,
    read_toml,
)

TOP_KEYS = {"name", "dimension", "source", "description", "pinned", "bars", "equations",
            "points", "derived", "expect", "accuracy", "expect_rigidity", "expect_classical"}
COORDINATE_PREFIXES = ("x_", "y_", "z_")


def _fail(file: str, fieldname: str, problem: str) -> DefinitionError:
    return DefinitionError(file, fieldname, problem)


def load_framework(path: str | Path) -> Framework:
    """Read and validate a framework definition file."""
    return framework_from_dict(read_toml(path), str(path))


def framework_from_dict(data: dict[str, Any], file: str = "<input>") -> Framework:
    """Validate parsed TOML data (see :func:`load_framework`)."""
    name = check_header(file, data, TOP_KEYS)
    dim = data.get("dimension")
    if isinstance(dim, bool) or not isinstance(dim, int) or dim not in (2, 3):
        raise _fail(file, "dimension", f"must be 2 or 3, got {dim!r}")
    accuracy = _accuracy(file, data.get("accuracy"))
    trees = _point_trees(file, data.get("points"), dim, accuracy is not None)
    derived = _derived_points(file, data.get("derived", {}), trees)
    equations = _equation_trees(file, data.get("equations", []), dim, set(trees) | set(derived))
    # the number field of every radical, then the exact coordinates
    radicals = [n for ts in trees.values() for t in ts for n in sqrt_nodes(t)]
    radicals += [n for _, t in equations for n in sqrt_nodes(t)]
    try:
        fld, values = radical_field(radicals, 1)
    except ExpressionError as e:
        raise _fail(file, "points", str(e)) from None
    points = {p: tuple(field_value(file, f"points.{p}[{k}]", t, values, fld)
                       for k, t in enumerate(ts)) for p, ts in trees.items()}
    without_bars = Framework(file, name, dim, points, fld, derived, (), (), values, None, None)
    bars = _bars(file, data.get("bars", []), without_bars)
    pinned = _pinned(file, data.get("pinned"), points, derived)
    expect = read_expectation(file, data.get("expect"))
    expect_rigidity = read_rigidity_expectation(file, data.get("expect_rigidity"))
    expect_classical = read_classical_expectation(file, data.get("expect_classical"))
    return Framework(file, name, dim, points, fld, derived, bars, tuple(equations),
                     values, pinned, expect, data.get("source", ""), data.get("description", ""),
                     accuracy, expect_rigidity, expect_classical, plain_data(data))


def _point_trees(file: str, pts: Any, dim: int, approximate: bool) -> dict[str, list[Node]]:
    """``[points]``: name -> the parsed coordinates (exact, or approximate with ``accuracy``)."""
    if not isinstance(pts, dict) or not pts:
        raise _fail(file, "points", "missing or empty table of point coordinates")
    trees: dict[str, list[Node]] = {}
    for p, coords in pts.items():
        if not is_name(p):
            raise _fail(file, f"points.{p}", "a point name must be letters, digits and _")
        if not isinstance(coords, list):
            raise _fail(file, f"points.{p}", f"expected a list of {dim} coordinates")
        if len(coords) != dim:
            raise _fail(file, f"points.{p}", f"expected {dim} coordinates, got {len(coords)}")
        trees[p] = [coordinate_tree(file, f"points.{p}[{k}]", c, approximate)
                    for k, c in enumerate(coords)]
    return trees


def _derived_points(file: str, der_raw: Any, pts: dict[str, Any]) -> dict[str, dict[str, Fraction]]:
    """``[derived]``: name -> its affine combination ``{point: weight}`` of points."""
    if not isinstance(der_raw, dict):
        raise _fail(file, "derived", "must be a table name = \"affine combination\"")
    derived: dict[str, dict[str, Fraction]] = {}
    point_index = {p: i for i, p in enumerate(pts)}
    for d, text in der_raw.items():
        where = f"derived.{d}"
        if not is_name(d):
            raise _fail(file, where, "a derived point name must be letters, digits and _")
        if d in pts:
            raise _fail(file, where, "name already used by a point")
        if not isinstance(text, str):
            raise _fail(file, where, 'expected a string such as "(M0 + M1)/2"')
        derived[d] = _affine_combination(file, where, text, point_index)
    return derived


def _equation_trees(file: str, eq_raw: Any, dim: int, known: set[str]) -> list[tuple[str, Node]]:
    """``equations``: (text, parsed tree) of each guidance equation (meaning ``= 0``) in the
    coordinates ``x_P, y_P[, z_P]`` of points and derived points; evaluated once the field is
    known."""
    if not isinstance(eq_raw, list):
        raise _fail(file, "equations", "must be a list of strings (each meaning '= 0')")
    coordinates = {prefix + p for prefix in COORDINATE_PREFIXES[:dim] for p in known}
    names = "/".join(p + "P" for p in COORDINATE_PREFIXES[:dim])
    describe = f"use {names} for a point or derived point P"
    equations = []
    for k, text in enumerate(eq_raw):
        where = f"equations[{k}]"
        if not isinstance(text, str):
            raise _fail(file, where, "must be a string (a polynomial meaning '= 0')")
        equations.append((text, polynomial_tree(file, where, text, coordinates, describe)))
    return equations


def _bars(file: str, bars_raw: Any, fw: Framework) -> tuple[tuple[str, str], ...]:
    """``bars``: pairs of distinct known points, no bar twice, none of length zero at X."""
    if not isinstance(bars_raw, list):
        raise _fail(file, "bars", 'must be a list of pairs such as ["A", "B"]')
    known = set(fw.points) | set(fw.derived)
    bars, seen = [], {}
    for k, bar in enumerate(bars_raw):
        where = f"bars[{k}]"
        if not (isinstance(bar, list) and len(bar) == 2 and all(isinstance(b, str) for b in bar)):
            raise _fail(file, where, f'expected a pair of names such as ["A", "B"], got {bar!r}')
        p, q = bar
        for n in (p, q):
            if n not in known:
                raise _fail(file, where, f"unknown point {n!r}")
        key = frozenset((p, q))
        if p == q:
            raise _fail(file, where, f"joins {p!r} to itself")
        if key in seen:
            raise _fail(file, where, f"duplicate bar {p}-{q} (same as bars[{seen[key]}])")
        seen[key] = k
        if all(fw.field.reduce(a - b).is_zero()
               for a, b in zip(fw.coordinates(p), fw.coordinates(q))):
            raise _fail(file, where, f"bar {p}-{q} has length zero ({p} and {q} coincide at X)")
        bars.append((p, q))
    return tuple(bars)


def _pinned(file: str, pinned: Any, pts: dict[str, Any], derived: dict[str, Any]
            ) -> tuple[str, ...] | None:
    """``pinned``: distinct points (not derived ones) whose coordinates are fixed."""
    if pinned is None:
        return None
    if not isinstance(pinned, list) or not all(isinstance(p, str) for p in pinned):
        raise _fail(file, "pinned", "must be a list of point names")
    for p in pinned:
        if p not in pts:
            raise _fail(file, "pinned", f"unknown point {p!r}" +
                        (" (derived points cannot be pinned)" if p in derived else ""))
    if len(set(pinned)) != len(pinned):
        raise _fail(file, "pinned", "lists a point twice")
    return tuple(pinned)


def _accuracy(file: str, raw: Any) -> Fraction | None:
    """``accuracy``: a positive number below 1, as a string ("1e-9") or a TOML float."""
    if raw is None:
        return None
    if isinstance(raw, bool) or not isinstance(raw, (str, float, int)):
        raise _fail(file, "accuracy", f'expected a number such as "1e-9", got {raw!r}')
    try:
        value = Fraction(repr(raw) if isinstance(raw, float) else str(raw).strip())
    except (ValueError, ZeroDivisionError):
        raise _fail(file, "accuracy", f'cannot read {raw!r} (write it like "1e-9")') from None
    if not 0 < value < 1:
        raise _fail(file, "accuracy", f"must be between 0 and 1 (exclusive), got {raw!r}")
    return value


def _affine_combination(file: str, where: str, text: str, index: dict[str, int]) -> dict[str, Fraction]:
    from pipeline.algebra.expr import evaluate

    try:
        tree = parse(text)
    except ExpressionError as e:
        raise _fail(file, where, f"cannot read {text!r}: {e}") from None
    n = len(index)

    def leaf(node: Node) -> Poly:
        if node[0] == "num":
            return Poly.const(n, node[1])
        if node[0] == "sqrt":
            raise ExpressionError("weights must be rational (no sqrt)")
        if node[1] not in index:
            raise ExpressionError(f"unknown point {node[1]!r} (derived points combine points)")
        return Poly.var(n, index[node[1]])

    def divide(a: Poly, b: Poly) -> Poly:
        if not b.is_constant() or b.constant_value() == 0:
            raise ExpressionError("can only divide by a nonzero number")
        return a.scale(1 / b.constant_value())

    try:
        v = evaluate(tree, leaf, divide)
    except ExpressionError as e:
        raise _fail(file, where, f"cannot read {text!r}: {e}") from None
    if v.total_degree() > 1 or (0,) * n in v.terms:
        raise _fail(file, where, f"{text!r} is not a linear combination of points")
    weights = {p: v.terms.get(tuple(int(j == i) for j in range(n)), Fraction(0)) for p, i in index.items()}
    weights = {p: w for p, w in weights.items() if w}
    if sum(weights.values()) != 1:
        raise _fail(file, where, f"weights of {text!r} sum to {sum(weights.values())}, not 1 "
                                 "(an affine combination is needed)")
    return weights
