"""A small parser for the exact expressions of definition files.

Definition files write coordinates (``"3/7"``, ``"-3*sqrt(2)/2"``), derived points
(``"(M0 + M1)/2"``) and extra equations (``"x_N01 + x_N23"``) as strings.  They are parsed
here into a tree of tuples, never handed to ``eval`` or to a computer algebra system:

- numbers: integers and decimal literals (``0.25`` is the exact fraction 1/4);
- names: letters, digits and ``_``, starting with a letter or ``_``;
- ``+ - * /``, powers ``^`` or ``**`` with a non-negative integer exponent, parentheses;
- the one function ``sqrt(...)`` of a constant expression.

>>> parse("-3*sqrt(2)/2")
('mul', ('neg', ('num', Fraction(3, 1))), ('sqrt', ('num', Fraction(2, 1))), ('inv', ('num', Fraction(2, 1))))
>>> parse("x - 2*y")
('add', ('name', 'x'), ('neg', ('mul', ('num', Fraction(2, 1)), ('name', 'y'))))
>>> sorted(names_in(parse("x_A^2 + 2*y_B")))
['x_A', 'y_B']
"""

from __future__ import annotations

import re
from fractions import Fraction
from math import comb
from typing import Any, Callable, Iterator, Mapping

from pipeline.errors import ExpressionError

Node = tuple  # ('num', Fraction) | ('name', str) | (op, child, ...)

_TOKEN = re.compile(r"\s*(?:([0-9]+(?:\.[0-9]*)?|\.[0-9]+)|([A-Za-z_][A-Za-z0-9_]*)|(\*\*|[-+*/^()]))",
                    re.ASCII)  # only ASCII digits are digits
FUNCTIONS = ("sqrt",)
MAX_EXPONENT = 64
MAX_DIGITS = 1000         # of one number literal
MAX_DEGREE = 256          # of the polynomial an expression can expand to
MAX_TERMS = 20_000        # of that polynomial (an upper bound from the tree)
MAX_BITS = 14_000         # of its coefficients (about 4200 digits)
MAX_WORK = 20_000_000     # term multiplications needed to expand it


def _tokens(text: str) -> list[tuple[str, str]]:
    out, pos = [], 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise ExpressionError(f"unexpected character {text[pos:].strip()[:1]!r} at position {pos + 1}")
        number, name, op = m.groups()
        if number is not None:
            if len(number) > MAX_DIGITS:
                raise ExpressionError(f"a number of {len(number)} digits (the limit is {MAX_DIGITS})")
            out.append(("num", number))
        elif name is not None:
            out.append(("name", name))
        else:
            out.append(("op", "^" if op == "**" else op))
        pos = m.end()
    return out


MAX_LENGTH = 100_000   # characters of one expression
MAX_NESTING = 500      # parentheses and sqrt( inside each other


class _Frame:
    """One level of parentheses (or the argument of ``sqrt``, or the whole expression): the
    finished terms of its sum, the factors of the current product, the pending unary sign."""

    __slots__ = ("kind", "terms", "factors", "sign", "minus", "divide")

    def __init__(self, kind: str) -> None:
        self.kind = kind          # "top", "(" or a function name
        self.terms: list[Node] = []
        self.factors: list[Node] = []
        self.sign = 1             # unary signs in front of the next factor
        self.minus = False        # the current term follows a binary "-"
        self.divide = False       # the next factor follows "/"

    def add_factor(self, node: Node) -> None:
        if self.sign < 0:
            node = ("neg", node)
        self.sign = 1
        self.factors.append(("inv", node) if self.divide else node)
        self.divide = False

    def end_term(self) -> None:
        f = self.factors
        term = f[0] if len(f) == 1 and f[0][0] != "inv" else ("mul", *f)
        self.terms.append(("neg", term) if self.minus else term)
        self.factors = []

    def value(self) -> Node:
        self.end_term()
        return self.terms[0] if len(self.terms) == 1 else ("add", *self.terms)


def _parse_tokens(toks: list[tuple[str, str]]) -> Node:
    """Operator precedence without recursion: an explicit stack of :class:`_Frame`, so the
    length of a sum, a product or a chain of signs is not limited by Python's stack.  One
    loop over the tokens on purpose (a little over 60 lines): its two states (expecting an
    operand or an operator) share the frame stack and the position, which helper functions
    would have to pass back and forth."""
    stack = [_Frame("top")]
    i, operand = 0, True     # operand: the next token must start a factor
    while i < len(toks):
        kind, text = toks[i]
        i += 1
        frame = stack[-1]
        if operand:
            if (kind, text) in (("op", "-"), ("op", "+")):
                frame.sign *= -1 if text == "-" else 1
                continue
            if (kind, text) == ("op", "(") or (kind == "name" and i < len(toks)
                                                and toks[i] == ("op", "(")):
                if kind == "name":
                    if text not in FUNCTIONS:
                        raise ExpressionError(f"unknown function {text!r} (only sqrt is allowed)")
                    i += 1
                if len(stack) > MAX_NESTING:
                    raise ExpressionError(f"parentheses nested deeper than {MAX_NESTING}")
                stack.append(_Frame("(" if kind == "op" else text))
                continue
            if kind == "num":
                node: Node = ("num", Fraction(text))
            elif kind == "name":
                node = ("name", text)
            else:
                raise ExpressionError(f"unexpected {text!r}")
        else:
            if kind == "op" and text in "*/":
                frame.divide, operand = text == "/", True
                continue
            if kind == "op" and text in "+-":
                frame.end_term()
                frame.minus, operand = text == "-", True
                continue
            if (kind, text) != ("op", ")"):
                raise ExpressionError(f"unexpected {text!r} after the expression"
                                      if frame.kind == "top" else f"expected ')', found {text!r}")
            if frame.kind == "top":
                raise ExpressionError("unexpected ')' after the expression")
            stack.pop()
            node = frame.value()
            if frame.kind != "(":
                node = (frame.kind, node)
            frame = stack[-1]
        # a complete atom: an optional power, then it is a factor of the current product
        if i < len(toks) and toks[i] == ("op", "^"):
            if i + 1 >= len(toks):
                raise ExpressionError("unexpected end of expression")
            ekind, etext = toks[i + 1]
            if ekind != "num" or not etext.isdigit():
                raise ExpressionError("an exponent must be a non-negative integer")
            k = int(etext) if len(etext) <= 6 else MAX_EXPONENT + 1
            if k > MAX_EXPONENT:
                raise ExpressionError(f"exponent {etext[:12]} is larger than {MAX_EXPONENT}")
            node, i = ("pow", node, k), i + 2
        frame.add_factor(node)
        operand = False
    if operand or len(stack) > 1:
        raise ExpressionError("unexpected end of expression")
    return stack[0].value()


def parse(text: str) -> Node:
    """Parse ``text`` into an expression tree; raise :class:`ExpressionError` if malformed.

    Sums and products are n-ary nodes (``("add", t1, t2, ...)``, ``("mul", f1, f2, ...)``);
    ``a - b`` is ``("add", a, ("neg", b))`` and ``a / b`` is ``("mul", a, ("inv", b))``.
    """
    if not isinstance(text, str) or not text.strip():
        raise ExpressionError("empty expression")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"longer than {MAX_LENGTH} characters")
    tree = _parse_tokens(_tokens(text))
    check_size(tree)
    return tree


_SIZE_CAP = 1 << 64


class _Size:
    """Upper bounds of what expanding an expression produces: total degree, number of terms,
    bits of the coefficients, and the work (term multiplications) spent on the way.  Computed
    from the tree alone, before anything is expanded.  Every bound saturates at
    :data:`_SIZE_CAP` (far above every limit), so that computing the bounds of nested powers
    stays cheap: unsaturated, ``((((((x + y)^64)^64)^64)^64)^64)^64`` took minutes."""

    __slots__ = ("degree", "terms", "bits", "work")

    def __init__(self, degree: int, terms: int, bits: int, work: int = 0) -> None:
        self.degree, self.terms = min(degree, _SIZE_CAP), min(terms, _SIZE_CAP)
        self.bits, self.work = min(bits, _SIZE_CAP), min(work, _SIZE_CAP)

    def __add__(self, o: "_Size") -> "_Size":
        return _Size(max(self.degree, o.degree), self.terms + o.terms, max(self.bits, o.bits) + 1,
                     self.work + o.work + self.terms + o.terms)

    def __neg__(self) -> "_Size":
        return self

    def __mul__(self, o: "_Size") -> "_Size":
        return _Size(self.degree + o.degree, self.terms * o.terms,
                     self.bits + o.bits + min(self.terms, o.terms).bit_length(),
                     self.work + o.work + self.terms * o.terms)

    def __pow__(self, k: int) -> "_Size":
        if k == 0:
            return _Size(0, 1, 1, self.work)
        terms = comb(self.terms + k - 1, k)  # monomials of degree k in `terms` symbols
        return _Size(self.degree * k, terms, self.bits * k + k * self.terms.bit_length(),
                     self.work + terms * self.terms * k.bit_length())


def check_size(tree: Node) -> None:
    """Refuse an expression whose expansion would exceed the limits (:data:`MAX_DEGREE`,
    :data:`MAX_TERMS`, :data:`MAX_BITS`, :data:`MAX_WORK`), by a bound computed from the tree,
    so that validation takes bounded time: ``((2^64)^64)^64`` or ``((x + y + z)^64)^64`` is
    refused at once instead of being expanded."""
    def leaf(n: Node) -> _Size:
        if n[0] == "num":
            return _Size(0, 1, n[1].numerator.bit_length() + n[1].denominator.bit_length())
        return _Size(1 if n[0] == "name" else 0, 1, 1)

    for node in [tree] + [n[1] for n in walk(tree) if n[0] == "sqrt"]:
        size = evaluate(node, leaf, lambda a, b: _Size(a.degree, a.terms, a.bits + b.bits, a.work))
        for value, limit, what in ((size.degree, MAX_DEGREE, "the degree"),
                                   (size.terms, MAX_TERMS, "the number of terms"),
                                   (size.bits, MAX_BITS, "the bits of a coefficient"),
                                   (size.work, MAX_WORK, "the term multiplications")):
            if value > limit:
                raise ExpressionError(f"too large when expanded: {what} could reach "
                                      f"{_short(value)} (the limit is {limit})")


def _short(n: int) -> str:
    return "more than 10^19" if n >= _SIZE_CAP else str(n) if n < 10 ** 12 else \
        f"about 10^{len(str(n)) - 1}"


def walk(node: Node) -> Iterator[Node]:
    """All sub-trees of ``node``, parents before children (without recursion)."""
    stack = [node]
    while stack:
        n = stack.pop()
        yield n
        if n[0] in ("num", "name"):
            continue
        stack.extend(c for c in reversed(n[1:]) if isinstance(c, tuple))


def names_in(node: Node) -> set[str]:
    return {n[1] for n in walk(node) if n[0] == "name"}


def sqrt_nodes(node: Node) -> list[Node]:
    return [n for n in walk(node) if n[0] == "sqrt"]


def evaluate(node: Node, leaf: Callable[[Node], Any], divide: Callable[[Any, Any], Any]) -> Any:
    """Evaluate ``node`` in any ring: ``leaf`` maps 'num', 'name' and 'sqrt' nodes to values
    supporting ``+ - * **``; ``divide(a, b)`` implements ``a / b`` (or raises).  Iterative
    (post-order with an explicit stack): the depth of the tree does not matter."""
    values: list[Any] = []
    stack: list[tuple[Node, bool]] = [(node, False)]
    while stack:
        n, children_done = stack.pop()
        if n[0] in ("num", "name", "sqrt"):
            values.append(leaf(n))
            continue
        children = _operands(n)
        if not children_done:
            stack.append((n, True))
            stack.extend((c, False) for c in reversed(children))
            continue
        args = values[len(values) - len(children):]
        del values[len(values) - len(children):]
        values.append(_apply(n, args, divide))
    return values[0]


def _operands(node: Node) -> list[Node]:
    """The sub-trees whose values an operation needs (the divisor itself for ``inv``)."""
    if node[0] == "mul":
        return [c[1] if c[0] == "inv" else c for c in node[1:]]
    return [c for c in node[1:] if isinstance(c, tuple)]


def _apply(node: Node, args: list[Any], divide: Callable[[Any, Any], Any]) -> Any:
    kind = node[0]
    if kind == "neg":
        return -args[0]
    if kind == "pow":
        return args[0] ** node[2]
    if kind == "add":
        total = args[0]
        for a in args[1:]:
            total = total + a
        return total
    if kind == "mul":
        product = None
        for child, a in zip(node[1:], args):
            if child[0] == "inv":
                product = divide(a ** 0 if product is None else product, a)
            else:
                product = a if product is None else product * a
        return product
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
