"""A small parser for the exact expressions of definition files.

Definition files write coordinates (``"3/7"``, ``"-3*sqrt(2)/2"``), derived points
(``"(M0 + M1)/2"``) and extra equations (``"x_N01 + x_N23"``) as strings.  They are parsed
here into a tree of tuples, never handed to ``eval`` or to a computer algebra system:

- numbers: integers and decimal literals (``0.25`` is the exact fraction 1/4);
- names: letters, digits and ``_``, starting with a letter or ``_``;
- ``+ - * /``, powers ``^`` or ``**`` with a non-negative integer exponent, parentheses;
- the one function ``sqrt(...)`` of a constant expression.

>>> parse("-3*sqrt(2)/2")
('div', ('mul', ('neg', ('num', Fraction(3, 1))), ('sqrt', ('num', Fraction(2, 1)))), ('num', Fraction(2, 1)))
>>> sorted(names_in(parse("x_A^2 + 2*y_B")))
['x_A', 'y_B']
"""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Any, Callable, Iterator, Mapping

from pipeline.errors import ExpressionError

Node = tuple  # ('num', Fraction) | ('name', str) | (op, child, ...)

_TOKEN = re.compile(r"\s*(?:(\d+(?:\.\d*)?|\.\d+)|([A-Za-z_][A-Za-z0-9_]*)|(\*\*|[-+*/^()]))")
FUNCTIONS = ("sqrt",)
MAX_EXPONENT = 64


def _tokens(text: str) -> list[tuple[str, str]]:
    out, pos = [], 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise ExpressionError(f"unexpected character {text[pos:].strip()[:1]!r} at position {pos + 1}")
        number, name, op = m.groups()
        if number is not None:
            out.append(("num", number))
        elif name is not None:
            out.append(("name", name))
        else:
            out.append(("op", "^" if op == "**" else op))
        pos = m.end()
    return out


class _Parser:
    def __init__(self, text: str) -> None:
        self.toks = _tokens(text)
        self.i = 0

    def peek(self) -> tuple[str, str] | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def take(self) -> tuple[str, str]:
        tok = self.peek()
        if tok is None:
            raise ExpressionError("unexpected end of expression")
        self.i += 1
        return tok

    def expect(self, op: str) -> None:
        tok = self.take()
        if tok != ("op", op):
            raise ExpressionError(f"expected {op!r}, found {tok[1]!r}")

    def expr(self) -> Node:
        node = self.term()
        while self.peek() in (("op", "+"), ("op", "-")):
            op = self.take()[1]
            node = ("add" if op == "+" else "sub", node, self.term())
        return node

    def term(self) -> Node:
        node = self.unary()
        while self.peek() in (("op", "*"), ("op", "/")):
            op = self.take()[1]
            node = ("mul" if op == "*" else "div", node, self.unary())
        return node

    def unary(self) -> Node:
        if self.peek() == ("op", "-"):
            self.take()
            return ("neg", self.unary())
        if self.peek() == ("op", "+"):
            self.take()
            return self.unary()
        return self.power()

    def power(self) -> Node:
        base = self.atom()
        if self.peek() == ("op", "^"):
            self.take()
            kind, text = self.take()
            if kind != "num" or not text.isdigit():
                raise ExpressionError("an exponent must be a non-negative integer")
            k = int(text)
            if k > MAX_EXPONENT:
                raise ExpressionError(f"exponent {k} is larger than {MAX_EXPONENT}")
            return ("pow", base, k)
        return base

    def atom(self) -> Node:
        kind, text = self.take()
        if kind == "num":
            return ("num", Fraction(text))
        if kind == "name":
            if self.peek() == ("op", "("):
                if text not in FUNCTIONS:
                    raise ExpressionError(f"unknown function {text!r} (only sqrt is allowed)")
                self.take()
                arg = self.expr()
                self.expect(")")
                return (text, arg)
            return ("name", text)
        if text == "(":
            node = self.expr()
            self.expect(")")
            return node
        raise ExpressionError(f"unexpected {text!r}")


def parse(text: str) -> Node:
    """Parse ``text`` into an expression tree; raise :class:`ExpressionError` if malformed."""
    if not isinstance(text, str) or not text.strip():
        raise ExpressionError("empty expression")
    p = _Parser(text)
    node = p.expr()
    if p.peek() is not None:
        raise ExpressionError(f"unexpected {p.peek()[1]!r} after the expression")
    return node


def walk(node: Node) -> Iterator[Node]:
    """All sub-trees of ``node``, parents before children."""
    yield node
    if node[0] in ("num", "name"):
        return
    for child in node[1:]:
        if isinstance(child, tuple):
            yield from walk(child)


def names_in(node: Node) -> set[str]:
    return {n[1] for n in walk(node) if n[0] == "name"}


def sqrt_nodes(node: Node) -> list[Node]:
    return [n for n in walk(node) if n[0] == "sqrt"]


def evaluate(node: Node, leaf: Callable[[Node], Any], divide: Callable[[Any, Any], Any]) -> Any:
    """Evaluate ``node`` in any ring: ``leaf`` maps 'num', 'name' and 'sqrt' nodes to values
    supporting ``+ - * **``; ``divide(a, b)`` implements ``a / b`` (or raises)."""
    kind = node[0]
    if kind in ("num", "name", "sqrt"):
        return leaf(node)
    if kind == "neg":
        return -evaluate(node[1], leaf, divide)
    if kind == "pow":
        return evaluate(node[1], leaf, divide) ** node[2]
    a = evaluate(node[1], leaf, divide)
    b = evaluate(node[2], leaf, divide)
    if kind == "add":
        return a + b
    if kind == "sub":
        return a - b
    if kind == "mul":
        return a * b
    if kind == "div":
        return divide(a, b)
    raise ExpressionError(f"unknown node {kind!r}")


def to_sympy(node: Node) -> Any:
    """The tree of a constant expression as a sympy number (imports sympy: slow, so only
    called when a radical occurs)."""
    import sympy

    def leaf(n: Node) -> Any:
        if n[0] == "num":
            return sympy.Rational(n[1].numerator, n[1].denominator)
        if n[0] == "sqrt":
            return sympy.sqrt(to_sympy(n[1]))
        raise ExpressionError(f"{n[1]!r} is not a number")

    def divide(a: Any, b: Any) -> Any:
        if b == 0:
            raise ExpressionError("division by zero")
        return a / b

    return evaluate(node, leaf, divide)


def rational_value(node: Node, env: Mapping[str, Fraction] | None = None) -> Fraction:
    """Value of an expression without radicals (names looked up in ``env``)."""

    def leaf(n: Node) -> Fraction:
        if n[0] == "num":
            return n[1]
        if n[0] == "name" and env is not None and n[1] in env:
            return env[n[1]]
        if n[0] == "sqrt":
            raise ExpressionError("sqrt is not allowed here")
        raise ExpressionError(f"unknown name {n[1]!r}")

    def divide(a: Fraction, b: Fraction) -> Fraction:
        if b == 0:
            raise ExpressionError("division by zero")
        return a / b

    return evaluate(node, leaf, divide)
