"""Reading and validating framework definition files (TOML).

The format is a contract with users (README, "Definition files").  Every problem raises a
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

import re
import tomllib
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from .errors import DefinitionError, ExpressionError
from .expr import Node, names_in, parse, sqrt_nodes, walk
from .numberfield import NumberField, inverse, radical_field
from .poly import Poly, reduce_mod_minpoly

TOP_KEYS = {"name", "dimension", "source", "description", "pinned", "bars", "equations",
            "points", "derived", "expect", "accuracy"}
EXPECT_KEYS = {"flexion_order", "multiplicity", "source", "note"}
COORDINATE_PREFIXES = ("x_", "y_", "z_")


@dataclass(frozen=True)
class Expectation:
    """Published values for the regression suite (``[expect]``)."""

    flexion_order: int | str | None  # integer or "inf"
    multiplicity: int | None
    source: str


@dataclass(frozen=True)
class Framework:
    """A bar-joint framework in a configuration X, with exact coordinates in Q or Q(a).

    Coordinates are field elements (polynomials in the single variable ``a``).  ``derived``
    maps a name to its affine combination ``{point: weight}`` (weights sum to 1).
    """

    file: str
    name: str
    dimension: int
    points: dict[str, tuple[Poly, ...]]
    field: NumberField | None
    derived: dict[str, dict[str, Fraction]]
    bars: tuple[tuple[str, str], ...]
    equations: tuple[tuple[str, Node], ...]
    radicals: dict[Node, Poly]
    pinned: tuple[str, ...] | None
    expect: Expectation | None
    source: str = ""
    description: str = ""
    accuracy: Fraction | None = None

    def coordinates(self, name: str) -> tuple[Poly, ...]:
        """Coordinates at X of a point or a derived point."""
        if name in self.points:
            return self.points[name]
        mp = self.field.minpoly if self.field else None
        out = []
        for k in range(self.dimension):
            v = Poly(1)
            for p, w in self.derived[name].items():
                v = v + self.points[p][k].scale(w)
            out.append(reduce_mod_minpoly(v, mp))
        return tuple(out)


def _fail(file: str, fieldname: str, problem: str) -> DefinitionError:
    return DefinitionError(file, fieldname, problem)


def _is_name(s: Any) -> bool:
    return isinstance(s, str) and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", s) is not None


def _coordinate_tree(file: str, where: str, value: Any, approximate: bool = False) -> Node:
    if isinstance(value, bool):
        raise _fail(file, where, f"expected an exact number, got {value!r}")
    if isinstance(value, int):
        return ("num", Fraction(value))
    if isinstance(value, float) and approximate:
        if value != value or value in (float("inf"), float("-inf")):
            raise _fail(file, where, f"{value!r} is not a number")
        return ("num", Fraction(repr(value)))
    if isinstance(value, float):
        raise _fail(file, where, f"float {value!r} is not exact; write it as a string such as "
                                 f'"{Fraction(value).limit_denominator(10**6)}" or "sqrt(2)/2"')
    if isinstance(value, str):
        try:
            tree = parse(value)
        except ExpressionError as e:
            raise _fail(file, where, f"cannot read {value!r}: {e}") from None
        if names_in(tree):
            raise _fail(file, where, f"{value!r} is not a number (names are not allowed here)")
        return tree
    raise _fail(file, where, f"expected an exact number, got {type(value).__name__}")


def read_toml(path: str | Path) -> dict[str, Any]:
    """The parsed TOML of a definition file; a problem reading it is a DefinitionError."""
    file = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as e:
        raise _fail(file, "", f"cannot read the file ({e.strerror})") from None
    try:
        return tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError:
        raise _fail(file, "", "not UTF-8 text") from None
    except tomllib.TOMLDecodeError as e:
        raise _fail(file, "", f"TOML syntax error: {e}") from None


def load_framework(path: str | Path) -> Framework:
    """Read and validate a framework definition file."""
    return framework_from_dict(read_toml(path), str(path))


def check_header(file: str, data: dict[str, Any], allowed: set[str]) -> str:
    """Unknown top-level keys, ``name`` (returned), ``source`` and ``description``."""
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise _fail(file, unknown[0], f"unknown key (allowed: {', '.join(sorted(allowed))})")
    name = data.get("name")
    if not isinstance(name, str) or not name.strip():
        raise _fail(file, "name", "missing or not a non-empty string")
    for key in ("source", "description"):
        if key in data and not isinstance(data[key], str):
            raise _fail(file, key, "must be a string")
    return name


def framework_from_dict(data: dict[str, Any], file: str = "<input>") -> Framework:
    """Validate parsed TOML data (see :func:`load_framework`)."""
    name = check_header(file, data, TOP_KEYS)
    dim = data.get("dimension")
    if dim not in (2, 3) or isinstance(dim, bool):
        raise _fail(file, "dimension", f"must be 2 or 3, got {dim!r}")
    accuracy = _accuracy(file, data.get("accuracy"))

    # points ---------------------------------------------------------------------------
    pts = data.get("points")
    if not isinstance(pts, dict) or not pts:
        raise _fail(file, "points", "missing or empty table of point coordinates")
    trees: dict[str, list[Node]] = {}
    for p, coords in pts.items():
        if not _is_name(p):
            raise _fail(file, f"points.{p}", "a point name must be letters, digits and _")
        if not isinstance(coords, list):
            raise _fail(file, f"points.{p}", f"expected a list of {dim} coordinates")
        if len(coords) != dim:
            raise _fail(file, f"points.{p}", f"expected {dim} coordinates, got {len(coords)}")
        trees[p] = [_coordinate_tree(file, f"points.{p}[{k}]", c, accuracy is not None)
                    for k, c in enumerate(coords)]

    # derived points -------------------------------------------------------------------
    der_raw = data.get("derived", {})
    if not isinstance(der_raw, dict):
        raise _fail(file, "derived", "must be a table name = \"affine combination\"")
    derived: dict[str, dict[str, Fraction]] = {}
    point_index = {p: i for i, p in enumerate(pts)}
    for d, text in der_raw.items():
        where = f"derived.{d}"
        if not _is_name(d):
            raise _fail(file, where, "a derived point name must be letters, digits and _")
        if d in pts:
            raise _fail(file, where, "name already used by a point")
        if not isinstance(text, str):
            raise _fail(file, where, 'expected a string such as "(M0 + M1)/2"')
        derived[d] = _affine_combination(file, where, text, point_index)

    # equations (parsed now, evaluated after the field is known) -----------------------
    eq_raw = data.get("equations", [])
    if not isinstance(eq_raw, list):
        raise _fail(file, "equations", "must be a list of strings (each meaning '= 0')")
    known = set(pts) | set(derived)
    equations = []
    for k, text in enumerate(eq_raw):
        where = f"equations[{k}]"
        if not isinstance(text, str):
            raise _fail(file, where, "must be a string (a polynomial meaning '= 0')")
        try:
            tree = parse(text)
        except ExpressionError as e:
            raise _fail(file, where, f"cannot read {text!r}: {e}") from None
        for n in sorted(names_in(tree)):
            prefix, _, point = n.partition("_")
            if n[:2] not in COORDINATE_PREFIXES[:dim] or point not in known:
                allowed = "/".join(p + "P" for p in COORDINATE_PREFIXES[:dim])
                raise _fail(file, where, f"unknown symbol {n!r} (use {allowed} for a point or "
                                         "derived point P)")
        for node in walk(tree):
            if node[0] == "sqrt" and names_in(node[1]):
                raise _fail(file, where, "sqrt may only be taken of a number")
        equations.append((text, tree))

    # the number field and the exact coordinates ----------------------------------------
    radicals = [n for ts in trees.values() for t in ts for n in sqrt_nodes(t)]
    radicals += [n for _, t in equations for n in sqrt_nodes(t)]
    try:
        fld, values = radical_field(radicals, 1)
    except ExpressionError as e:
        raise _fail(file, "points", str(e)) from None
    points = {p: tuple(_field_value(file, f"points.{p}[{k}]", t, values, fld)
                       for k, t in enumerate(ts)) for p, ts in trees.items()}

    # bars ---------------------------------------------------------------------------------
    bars_raw = data.get("bars", [])
    if not isinstance(bars_raw, list):
        raise _fail(file, "bars", 'must be a list of pairs such as ["A", "B"]')
    bars, seen = [], {}
    fw_partial = Framework(file, name, dim, points, fld, derived, (), (), values, None, None)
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
        xp, xq = fw_partial.coordinates(p), fw_partial.coordinates(q)
        if all(reduce_mod_minpoly(a - b, fld.minpoly if fld else None).is_zero()
               for a, b in zip(xp, xq)):
            raise _fail(file, where, f"bar {p}-{q} has length zero ({p} and {q} coincide at X)")
        bars.append((p, q))

    # pinned -----------------------------------------------------------------------------
    pinned = data.get("pinned")
    if pinned is not None:
        if not isinstance(pinned, list) or not all(isinstance(p, str) for p in pinned):
            raise _fail(file, "pinned", "must be a list of point names")
        for p in pinned:
            if p not in pts:
                raise _fail(file, "pinned", f"unknown point {p!r}" +
                            (" (derived points cannot be pinned)" if p in derived else ""))
        if len(set(pinned)) != len(pinned):
            raise _fail(file, "pinned", "lists a point twice")
        pinned = tuple(pinned)

    expect = _expectation(file, data.get("expect"))
    return Framework(file, name, dim, points, fld, derived, tuple(bars), tuple(equations),
                     values, pinned, expect, data.get("source", ""), data.get("description", ""),
                     accuracy)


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


def _field_value(file: str, where: str, tree: Node, radicals: dict[Node, Poly],
                 fld: NumberField | None, names: dict[str, int] | None = None,
                 nvars: int = 1, what: str = "names") -> Poly:
    """The exact value of ``tree``: a field element (variable 0 is the generator ``a``), or
    with ``names`` a polynomial whose variable ``names[n]`` is the name n (``nvars`` variables
    in all; ``radicals`` must have that many too).  Division only by field elements."""
    from .expr import evaluate

    def leaf(n: Node) -> Poly:
        if n[0] == "num":
            return Poly.const(nvars, n[1])
        if n[0] == "name":
            return Poly.var(nvars, names[n[1]])
        return radicals[n]

    def divide(a: Poly, b: Poly) -> Poly:
        if not b.uses_only([0]):
            raise _fail(file, where, f"division by an expression in the {what} (it must be a "
                                     "polynomial in them)")
        return a * inverse(b, fld)

    try:
        v = evaluate(tree, leaf, divide)
    except ZeroDivisionError:
        raise _fail(file, where, "division by zero") from None
    return reduce_mod_minpoly(v, fld.minpoly if fld else None)


def polynomial_tree(file: str, where: str, text: str, allowed: set[str], describe: str) -> Node:
    """The parsed string ``text``: a polynomial in the names ``allowed`` (``describe`` says
    what they are, for the message), ``sqrt`` only of numbers."""
    try:
        tree = parse(text)
    except ExpressionError as e:
        raise _fail(file, where, f"cannot read {text!r}: {e}") from None
    bad = sorted(names_in(tree) - allowed)
    if bad:
        raise _fail(file, where, f"unknown symbol {bad[0]!r} ({describe})")
    for node in walk(tree):
        if node[0] == "sqrt" and names_in(node[1]):
            raise _fail(file, where, "sqrt may only be taken of a number")
    return tree


def _affine_combination(file: str, where: str, text: str, index: dict[str, int]) -> dict[str, Fraction]:
    from .expr import evaluate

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


def _expectation(file: str, raw: Any) -> Expectation | None:
    if raw is None:
        return None
    if not isinstance(raw, dict):
        raise _fail(file, "expect", "must be a table")
    unknown = sorted(set(raw) - EXPECT_KEYS)
    if unknown:
        raise _fail(file, f"expect.{unknown[0]}", f"unknown key (allowed: {', '.join(sorted(EXPECT_KEYS))})")
    order = raw.get("flexion_order")
    if order is not None and not (order == "inf" or (isinstance(order, int) and not isinstance(order, bool) and order >= 0)):
        raise _fail(file, "expect.flexion_order", f'must be a non-negative integer or "inf", got {order!r}')
    mult = raw.get("multiplicity")
    if mult is not None and not (isinstance(mult, int) and not isinstance(mult, bool) and mult >= 1):
        raise _fail(file, "expect.multiplicity", f"must be a positive integer, got {mult!r}")
    if isinstance(order, int) and mult is not None and order != mult - 1:
        raise _fail(file, "expect", f"flexion_order {order} is not multiplicity {mult} minus 1")
    if order == "inf" and mult is not None:
        raise _fail(file, "expect", 'a multiplicity cannot go with flexion_order "inf"')
    if order is None and mult is not None:
        order = mult - 1
    source = raw.get("source")
    if not isinstance(source, str) or not source.strip():
        raise _fail(file, "expect.source", "published values need a citation")
    return Expectation(order, mult, source)
