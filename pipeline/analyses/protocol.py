"""One analysis protocol: every analysis is declared once, and every face runs it the same way.

An :class:`Analysis` declares

- its ``name`` (the sub-command; ``command`` when it sits under another, as ``rpr
  hierarchy``), a one-line ``help`` and the model ``kinds`` it accepts;
- its ``options``: a frozen dataclass deriving from :class:`Options` whose fields are made
  with :func:`option` (help text, flag, metavar, choices) and which checks itself on
  construction (a bad value raises ``ValueError("name: why")``);
- ``prepare(model, options)``: everything that can fail on bad input, raising
  :class:`~pipeline.errors.DefinitionError`; it builds the system (or matrix) once;
- ``compute(prepared, options)``: the CAS and numerical work only; it returns plain,
  JSON-serialisable *raw output*, self-contained: with it alone ``judge`` can decide, so raw
  outputs recorded from a real run test the judging in milliseconds
  (``tests/recordings/``);
- ``judge(raw)``: pure: the typed result, which carries one :data:`Outcome`, its JSON
  ``schema`` id and ``to_json()``;
- ``text(result)``: the report for people.

An analysis whose domain function decides as it computes (linkage, infinitesimal,
shakiness, classical, compare) is split by a transcript of its back-end calls
(:mod:`pipeline.analyses.replayed`): the raw output is the model's definition data and the
transcript, and ``judge`` runs the same function again with the transcript answering.  One
not yet split would declare a ``compute`` that returns the typed result and
:func:`already_judged` as ``judge``; it gets the command line, the outcome and the batch
status like the others, and cannot be tested on recordings until it is split
(``docs/architecture.md``, "How an analysis is declared").

:func:`run` is prepare, compute, judge.  The command line builds the sub-command from the
declaration and maps the outcome to the exit status (:data:`EXIT_STATUS`); ``flexion batch``
stores :data:`BATCH_STATUS` of the outcome as the row's status; the API function is
:func:`run` with the options as keyword arguments.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Callable, Literal, Protocol, get_args

from pipeline.analyses.models import checked_timeout
from pipeline.errors import DefinitionError

Outcome = Literal["ok", "disagree", "undecided", "failed"]
"""What an analysis concluded: ``ok`` (answered, and its independent checks agree),
``disagree`` (two methods or checks that answered differ), ``undecided`` (it ran, and could not
decide within its limits), ``failed`` (a back-end failed: a CAS error, a crash, a missing
program)."""
OUTCOMES: tuple[str, ...] = get_args(Outcome)

#: the exit status of a command whose worst outcome over its files is this one (the module
#: docstring of :mod:`pipeline.cli` lists every status)
EXIT_STATUS = {"ok": 0, "disagree": 1, "undecided": 3, "failed": 3}

#: the status of a row of ``flexion batch``'s store (:data:`pipeline.batch.analyses.STATUSES`)
BATCH_STATUS = {"ok": "ok", "disagree": "disagree", "undecided": "not-decided",
                "failed": "cas-error"}

#: worst first: the outcome of several files is the first of these that any of them has
SEVERITY = ("disagree", "failed", "undecided", "ok")


def worst_outcome(outcomes: list[str]) -> str:
    """The outcome of several results (:data:`SEVERITY`); ``ok`` for none.

    >>> worst_outcome(["ok", "undecided", "ok"]), worst_outcome(["undecided", "disagree"])
    ('undecided', 'disagree')
    """
    return next((o for o in SEVERITY if o in outcomes), "ok")


def plain(raw: dict[str, Any]) -> dict[str, Any]:
    """``raw`` as JSON gives it back (tuples become lists): what ``compute`` returns, so that
    a raw output read from a recording equals the one just computed.

    >>> plain({"charts": ((0, 32), (-1, 0))})
    {'charts': [[0, 32], [-1, 0]]}
    """
    import json

    return json.loads(json.dumps(raw))


def already_judged(result: Any) -> Any:
    """The ``judge`` of an analysis whose ``compute`` returns the typed result itself (module
    docstring): the result unchanged."""
    return result


def option(default: Any, help: str, *, flag: str | None = None, metavar: str | None = None,
           choices: tuple[str, ...] | None = None) -> Any:
    """A field of an :class:`Options` dataclass with what the command line needs: the help
    text, the flag (default ``--`` and the field's name with ``-`` for ``_``; a boolean whose
    default is true gets ``--no-NAME``), the metavar and the choices."""
    return dataclasses.field(default=default, metadata={
        "help": help, "flag": flag, "metavar": metavar, "choices": choices})


@dataclass(frozen=True)
class Options:
    """The options every analysis has; subclasses add theirs and extend :meth:`check`."""

    timeout: float = option(120.0, "wall-clock limit per method and file in seconds "
                                   "(default 120)", metavar="S")

    def __post_init__(self) -> None:
        self.check()

    def check(self) -> None:
        """Raise ``ValueError("field: why")`` for a value the analysis cannot use."""
        checked_timeout(self.timeout)


def option_fields(options: type[Options]) -> list[dataclasses.Field]:
    """The command-line fields of an options class (those made by :func:`option`), in
    declaration order (``timeout`` last)."""
    fields = [f for f in dataclasses.fields(options) if "help" in f.metadata]
    return [f for f in fields if f.name != "timeout"] + [f for f in fields if f.name == "timeout"]


class Result(Protocol):
    """What ``judge`` returns: a typed result with an outcome, a schema id and its JSON."""

    @property
    def outcome(self) -> str: ...

    def to_json(self) -> dict[str, Any]: ...


@dataclass(frozen=True)
class Analysis:
    """The declaration of one analysis (module docstring)."""

    name: str
    help: str
    kinds: tuple[str, ...]
    options: type[Options]
    prepare: Callable[[Any, Any], Any]
    compute: Callable[[Any, Any], dict[str, Any]]
    judge: Callable[[dict[str, Any]], Any]
    text: Callable[[Any], str]
    schema: str
    file_help: str = "definition file (TOML)"
    #: the command line's words for it when they are not ``name`` (``rpr hierarchy``)
    command: str = ""

    def accepts(self, model: Any) -> None:
        """Raise :class:`DefinitionError` if the model is not of a kind this analysis takes."""
        from pipeline.analyses.models import model_kind

        kind = model_kind(model)
        if kind not in self.kinds:
            wanted = " or ".join(KIND_FILES[k] for k in self.kinds)
            raise DefinitionError(getattr(model, "file", "<input>"), "",
                                  f"flexion {self.command or self.name} needs {wanted}; this "
                                  f"is a {kind} file")


#: what a file of each model kind is, for the message of a file of the wrong kind
KIND_FILES = {"framework": "a framework file (points and bars)",
              "linkage": "a linkage file ([[joints]])",
              "constraints": "a constraint-equation file (variables, equations, point)",
              "manipulator": "a 3-RPR manipulator file (base and platform)",
              "platform": "a Stewart–Gough platform file (six base and platform points)"}


def run(analysis: Analysis, model: Any, options: Options) -> Any:
    """``judge(compute(prepare(model)))`` of ``analysis`` with ``options``."""
    analysis.accepts(model)
    prepared = analysis.prepare(model, options)
    return analysis.judge(analysis.compute(prepared, options))
