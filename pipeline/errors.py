"""Exceptions of the pipeline, each with a precise meaning.

A :class:`DefinitionError` is bad user input: the command line prints its one-line message
and exits with status 2.  Back-end failures are in :mod:`pipeline.backends.runner`.
"""

from __future__ import annotations


class DefinitionError(ValueError):
    """A definition file is not valid.

    The message names the file, the field and the problem in one sentence, e.g.
    ``data/x.toml: points.M0: expected 2 coordinates, got 3``.
    """

    def __init__(self, file: str, field: str, problem: str) -> None:
        self.file = file
        self.field = field
        self.problem = problem
        where = f"{file}: {field}" if field else file
        super().__init__(one_line(f"{where}: {problem}"))


def one_line(text: str) -> str:
    """``text`` with control characters (newlines, terminal escapes) written as escapes, so
    that a message is one line and prints as it reads.

    >>> one_line("points.A\\nB: x\\x1b[31m")
    'points.A\\\\nB: x\\\\x1b[31m'
    """
    return "".join(c if c.isprintable() or c == " " else repr(c)[1:-1] for c in text)


class ExpressionError(ValueError):
    """An exact expression could not be parsed or evaluated (position-free message)."""
