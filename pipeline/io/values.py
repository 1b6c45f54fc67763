"""What every definition-file reader shares: reading the TOML, the header (``name``,
``source``, ``description``), names, exact numbers (integers, fractions, decimals, radicals;
binary floats only where a file declares ``accuracy``), and polynomial strings evaluated to
field elements.  Every problem is a :class:`~pipeline.errors.DefinitionError` naming the file,
the field and the problem."""

from __future__ import annotations

import math
import re
import tomllib
from fractions import Fraction
from pathlib import Path
from typing import Any

from pipeline.algebra.expr import MAX_DIGITS, Node, evaluate, names_in, parse, rational_value, walk
from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.errors import DefinitionError, ExpressionError


def _fail(file: str, fieldname: str, problem: str) -> DefinitionError:
    return DefinitionError(file, fieldname, problem)


def is_name(s: Any) -> bool:
    return isinstance(s, str) and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", s) is not None


def coordinate_tree(file: str, where: str, value: Any, approximate: bool = False) -> Node:
    """The parsed number ``value`` of the field ``where``: a TOML integer, or a string with an
    exact expression (integers, fractions, decimals, ``sqrt``; no names).  A TOML float is
    refused (it is not the number its author meant) unless the file declares its coordinates
    ``approximate``; NaN and infinities are never numbers.

    >>> coordinate_tree("f.toml", "points.A[0]", "0.75")
    ('num', Fraction(3, 4))
    >>> coordinate_tree("f.toml", "points.A[0]", 0.5)
    Traceback (most recent call last):
    ...
    pipeline.errors.DefinitionError: f.toml: points.A[0]: float 0.5 is not exact; write it as a string such as "1/2" or "sqrt(2)/2"
    """
    if isinstance(value, bool):
        raise _fail(file, where, f"expected an exact number, got {value!r}")
    if isinstance(value, int):
        if abs(value).bit_length() > MAX_DIGITS * 3.33:
            raise _fail(file, where, f"an integer of more than {MAX_DIGITS} digits")
        return ("num", Fraction(value))
    if isinstance(value, float) and not math.isfinite(value):
        raise _fail(file, where, f"{value!r} is not a number")
    if isinstance(value, float) and approximate:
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
        check_radicands(file, where, tree)
        return tree
    raise _fail(file, where, f"expected an exact number, got {type(value).__name__}")


def check_radicands(file: str, where: str, tree: Node) -> None:
    """A square root of a negative rational is refused here, where the field is known
    (coordinates are real numbers)."""
    for node in walk(tree):
        if node[0] == "sqrt":
            try:
                r = rational_value(node[1])
            except ExpressionError:
                continue  # a nested radical: the number field checks it
            if r < 0:
                raise _fail(file, where, f"sqrt of a negative number ({r}): coordinates must "
                                         "be real")


#: the largest definition or job file read, in bytes (a 20,000-point framework takes about
#: 1 MB); anything larger is refused before it is read
MAX_FILE_BYTES = 64 * 1024 * 1024


def read_file_bytes(path: str | Path, limit: int | None = None) -> bytes:
    """The contents of a regular file of at most ``limit`` bytes (default
    :data:`MAX_FILE_BYTES`).  A FIFO, a device
    (``/dev/zero``), a directory or a larger file is a DefinitionError, decided without
    blocking: the file is opened non-blocking and checked with ``fstat`` before any read, and
    at most ``limit + 1`` bytes are ever read (a file that grows while it is read)."""
    import os
    import stat

    file = str(path)
    limit = MAX_FILE_BYTES if limit is None else limit
    try:
        fd = os.open(file, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise _fail(file, "", f"cannot read the file ({e.strerror})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = ("a FIFO" if stat.S_ISFIFO(st.st_mode) else "a directory"
                    if stat.S_ISDIR(st.st_mode) else "a device" if stat.S_ISCHR(st.st_mode)
                    or stat.S_ISBLK(st.st_mode) else "a socket" if stat.S_ISSOCK(st.st_mode)
                    else "not a regular file")
            raise _fail(file, "", f"not a regular file ({kind}): only regular files are read")
        if st.st_size > limit:
            raise _fail(file, "", f"too large ({st.st_size} bytes; at most {limit})")
        os.set_blocking(fd, True)
        with os.fdopen(fd, "rb", closefd=True) as f:
            fd = -1
            raw = f.read(limit + 1)
    except OSError as e:
        raise _fail(file, "", f"cannot read the file ({e.strerror})") from None
    finally:
        if fd >= 0:
            os.close(fd)
    if len(raw) > limit:
        raise _fail(file, "", f"too large (more than {limit} bytes)")
    return raw


def write_atomically(path: Path, text: str) -> None:
    """Write a file so that a reader sees the old or the new content, never a partial one
    (a temporary file beside it, renamed when complete)."""
    import os

    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def read_toml(path: str | Path) -> dict[str, Any]:
    """The parsed TOML of a definition file (a regular file of at most
    :data:`MAX_FILE_BYTES`: :func:`read_file_bytes`); a problem reading it is a
    DefinitionError."""
    file = str(path)
    raw = read_file_bytes(path)
    try:
        return tomllib.loads(raw.decode("utf-8-sig"))  # a byte-order mark is not content
    except UnicodeDecodeError:
        raise _fail(file, "", "not UTF-8 text") from None
    except tomllib.TOMLDecodeError as e:
        raise _fail(file, "", f"TOML syntax error: {e}") from None
    except ValueError as e:  # an integer beyond Python's 4300-digit conversion limit
        raise _fail(file, "", f"cannot read a number: {str(e).split(';')[0]}") from None
    except RecursionError:
        raise _fail(file, "", "arrays or tables nested too deeply") from None


def plain_data(data: dict[str, Any]) -> dict[str, Any] | None:
    """A copy of definition-file data in plain JSON types (what a raw output may hold), or
    None if it has a value JSON cannot hold (a TOML date, say) or a float that JSON would not
    give back as it is (NaN or an infinity: the readers refuse those anyway).

    >>> plain_data({"points": {"A": [0, "1/2"]}})
    {'points': {'A': [0, '1/2']}}
    >>> plain_data({"when": __import__("datetime").date(2026, 1, 1)}) is None
    True
    """
    import json

    try:
        return json.loads(json.dumps(data, allow_nan=False))
    except (TypeError, ValueError):
        return None


def check_header(file: str, data: dict[str, Any], allowed: set[str]) -> str:
    """Unknown top-level keys, ``name`` (returned), ``source`` and ``description``."""
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise _fail(file, unknown[0], f"unknown key (allowed: {', '.join(sorted(allowed))})")
    name = data.get("name")
    if not isinstance(name, str) or not name.strip():
        raise _fail(file, "name", "missing or not a non-empty string")
    if not all(c.isprintable() for c in name):
        raise _fail(file, "name", "contains control characters (a newline, a terminal escape)")
    for key in ("source", "description"):
        if key in data and not isinstance(data[key], str):
            raise _fail(file, key, "must be a string")
        if key in data and not all(c.isprintable() or c in "\n\t" for c in data[key]):
            raise _fail(file, key, "contains control characters (a terminal escape)")
    return name


def pose_keys(file: str, data: dict[str, Any], first: tuple[str, str], second: tuple[str, str],
              alternative: tuple[str, str]) -> bool:
    """A pose given by two keys that go together (``first``, ``second``) or by one other key
    (``alternative``), each a pair (key, what it holds); whether a pose is given.

    >>> pose_keys("f.toml", {"pose": [1, 0, 0, 0]}, ("rotation", "[c, s]"),
    ...           ("position", "[x, y]"), ("pose", "[q0, q1, q2, q3]"))
    True
    """
    (a, a_text), (b, b_text), (alt, alt_text) = first, second, alternative
    if (a in data) != (b in data):
        raise _fail(file, b if a in data else a, f"missing: {a} {a_text} and {b} {b_text} go "
                                                 "together")
    if a in data and alt in data:
        raise _fail(file, a, f"give the pose either as {alt} {alt_text} or as {a} and {b}, "
                             "not both")
    return a in data or alt in data


def field_value(file: str, where: str, tree: Node, radicals: dict[Node, Poly],
                 fld: Field, names: dict[str, int] | None = None,
                 nvars: int = 1, what: str = "names") -> Poly:
    """The exact value of ``tree``: a field element (variable 0 is the generator ``a``), or
    with ``names`` a polynomial whose variable ``names[n]`` is the name n (``nvars`` variables
    in all; ``radicals`` must have that many too).  Division only by field elements."""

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
        return a * fld.inverse(b)

    try:
        v = evaluate(tree, leaf, divide)
    except ZeroDivisionError:
        raise _fail(file, where, "division by zero") from None
    return fld.reduce(v)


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
    check_radicands(file, where, tree)
    return tree


def parameter_names(file: str, raw: Any, reserved: str = "", why: str = "") -> tuple[str, ...]:
    """``parameters = ["a", "b"]``: names of symbolic parameters, treated as generic; a name
    matching the regular expression ``reserved`` is refused (``why`` says what it means).

    >>> parameter_names("f.toml", ["l", "h"])
    ('l', 'h')
    """
    if raw is None:
        return ()
    if not isinstance(raw, list) or not raw:
        raise _fail(file, "parameters", 'expected a non-empty list of names such as ["a", "b"]')
    for k, v in enumerate(raw):
        if not is_name(v) or v == "sqrt" or (reserved and re.fullmatch(reserved, v)):
            raise _fail(file, f"parameters[{k}]", f"not a valid parameter name: {v!r} (letters, "
                                                  f"digits and _{'; ' + why if why else ''})")
    if len(set(raw)) != len(raw):
        raise _fail(file, "parameters", "lists a name twice")
    return tuple(raw)
