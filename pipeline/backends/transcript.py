"""A transcript of back-end calls: what an analysis asked the CAS and what came back, so that
the analysis can be run again on the transcript alone, without the CAS.

An analysis whose Python side decides as it computes (the cones of each order decide whether
the next order or a rank stratum is computed: ``flexion linkage``) cannot hand ``judge`` a
fixed set of CAS outputs.  Instead, its back-end entry points are marked :func:`taped`, and
so are the exact computations too costly to repeat when judging (the kernels of a large
rigidity matrix, the flexion-order methods run as a check).
Inside :func:`recording`, each call of a taped function runs as usual and its answer (the
returned value, or the :class:`~pipeline.backends.runner.CasError` it raised) is appended to
the transcript, encoded as plain JSON (:func:`encode`).  Inside :func:`replaying`, the same
calls return the recorded answers in order, and nothing is run; a call that is not the next
one recorded, or the same one with other arguments (a hash of them is kept beside each
answer), is a :class:`TranscriptMismatch` (the analysis took another path than the one
recorded, or asked another question: the recording is stale).  Outside both, a taped function is the function itself.

A taped call made by another taped function is part of the outer call and is not recorded
on its own.  The domain functions read the time through :func:`clock`, which is taped too, so
their measured seconds and their time budgets replay as they were.  The state is a context variable: threads and the workers of ``flexion batch``
each start without a transcript.

>>> @taped("example.square")
... def square(x):
...     return (x * x, "example 1.0")
>>> with recording() as calls:
...     square(3)
(9, 'example 1.0')
>>> [sorted(c) for c in calls]
[['answer', 'arguments', 'call']]
>>> with replaying(calls):
...     square(3)
(9, 'example 1.0')
"""

from __future__ import annotations

import contextvars
import dataclasses
import functools
import importlib
import time
from contextlib import contextmanager
from fractions import Fraction
from typing import Any, Callable, Iterator

from pipeline.algebra.poly import Poly
from pipeline.backends import runner


class TranscriptMismatch(RuntimeError):
    """A replayed analysis made a back-end call the transcript does not have next."""


@dataclasses.dataclass
class _State:
    mode: str                           # "record" or "replay"
    calls: list[dict[str, Any]]
    position: int = 0
    depth: int = 0                      # > 0 inside a recorded call


_STATE: contextvars.ContextVar[_State | None] = contextvars.ContextVar("transcript", default=None)


def taped(name: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Mark a back-end entry point: its calls are recorded and replayed under ``name``
    (module docstring).  Its answers must be made of what :func:`encode` knows."""
    def mark(fn: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(fn)
        def call(*args: Any, **kwargs: Any) -> Any:
            state = _STATE.get()
            if state is None or state.depth:
                return fn(*args, **kwargs)
            if state.mode == "replay":
                return _replay(state, name, arguments_digest(args, kwargs))
            state.depth += 1
            digest = arguments_digest(args, kwargs)
            try:
                answer = fn(*args, **kwargs)
            except runner.CasError as e:
                state.calls.append(_entry(name, digest, error=error_json(e)))
                raise
            finally:
                state.depth -= 1
            state.calls.append(_entry(name, digest, answer=encode(answer)))
            return answer
        return call
    return mark


@taped("clock")
def clock() -> float:
    """``time.perf_counter()``, recorded like a back-end answer: a domain function that
    measures its seconds or shares a time budget with this clock replays the same seconds and
    takes the same branches (a budget used up live is used up when judged)."""
    return time.perf_counter()


def arguments_digest(args: tuple, kwargs: dict) -> str | None:
    """A short hash of a call's arguments as :func:`encode` writes them, or None when they
    hold something it does not know (then the arguments are not checked on replay)."""
    import hashlib
    import json

    try:
        text = json.dumps(encode([list(args), {str(k): v for k, v in kwargs.items()}]),
                          sort_keys=True)
    except (TypeError, ValueError):
        return None
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _entry(name: str, digest: str | None, **result: Any) -> dict[str, Any]:
    entry: dict[str, Any] = {"call": name}
    if digest is not None:
        entry["arguments"] = digest
    entry.update(result)
    return entry


def _replay(state: _State, name: str, digest: str | None) -> Any:
    if state.position >= len(state.calls):
        raise TranscriptMismatch(f"the analysis called {name} after the last recorded call "
                                 f"({len(state.calls)} recorded)")
    entry = state.calls[state.position]
    if entry["call"] != name:
        raise TranscriptMismatch(f"call {state.position + 1}: the analysis called {name}, the "
                                 f"transcript has {entry['call']}")
    if "arguments" in entry and digest is not None and entry["arguments"] != digest:
        raise TranscriptMismatch(f"call {state.position + 1}: the analysis called {name} with "
                                 "other arguments than the transcript's")
    state.position += 1
    if "error" in entry:
        raise error_from_json(entry["error"])
    return decode(entry["answer"])


@contextmanager
def recording() -> Iterator[list[dict[str, Any]]]:
    """Record the taped calls made inside the block into the list it yields."""
    calls: list[dict[str, Any]] = []
    token = _STATE.set(_State("record", calls))
    try:
        yield calls
    finally:
        _STATE.reset(token)


@contextmanager
def replaying(calls: list[dict[str, Any]]) -> Iterator[None]:
    """Answer the taped calls made inside the block from ``calls``, in order; every recorded
    call must be used (else :class:`TranscriptMismatch` at the end of the block)."""
    state = _State("replay", calls)
    token = _STATE.set(state)
    try:
        yield
    finally:
        _STATE.reset(token)
    if state.position != len(calls):
        raise TranscriptMismatch(f"the analysis used {state.position} of the "
                                 f"{len(calls)} recorded calls")


def error_json(e: runner.CasError) -> dict[str, str]:
    """A back-end error as plain data: its class (one of :mod:`pipeline.backends.runner`),
    the back-end and the message."""
    text = str(e)
    message = text[len(e.backend) + 2:] if text.startswith(f"{e.backend}: ") else text
    return {"class": type(e).__name__, "backend": e.backend, "message": message}


def error_from_json(data: dict[str, str]) -> runner.CasError:
    """The error :func:`error_json` wrote."""
    cls = getattr(runner, data["class"], None)
    if not (isinstance(cls, type) and issubclass(cls, runner.CasError)):
        raise ValueError(f"error: {data['class']!r} is not a back-end error class")
    return cls(data["backend"], data["message"])


def encode(value: Any) -> Any:
    """``value`` as plain JSON data that :func:`decode` turns back into an equal value:
    numbers, strings, booleans and None as they are; lists as lists; tuples, dicts,
    fractions, polynomials and the dataclasses of this package tagged (``{"tuple": [...]}``,
    ``{"dict": [[key, value], ...]}``, ``{"fraction": "p/q"}``, ``{"poly": [nvars, terms]}``,
    ``{"dataclass": "module:Name", "fields": {...}}``), so that every dict in the result is a
    tag.

    >>> encode({1: (Fraction(1, 2), [True, None])})
    {'dict': [[1, {'tuple': [{'fraction': '1/2'}, [True, None]]}]]}
    >>> decode(encode({1: (Fraction(1, 2), [True, None])}))
    {1: (Fraction(1, 2), [True, None])}
    """
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, Fraction):
        return {"fraction": str(value)}
    if isinstance(value, list):
        return [encode(v) for v in value]
    if isinstance(value, tuple):
        return {"tuple": [encode(v) for v in value]}
    if isinstance(value, dict):
        return {"dict": [[encode(k), encode(v)] for k, v in value.items()]}
    if isinstance(value, Poly):
        return {"poly": [value.nvars, encode(value.monomials)]}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        cls = type(value)
        if not cls.__module__.startswith("pipeline."):
            raise TypeError(f"answer: cannot record a {cls.__qualname__} (not of this package)")
        return {"dataclass": f"{cls.__module__}:{cls.__qualname__}",
                "fields": {f.name: encode(getattr(value, f.name))
                           for f in dataclasses.fields(value)}}
    raise TypeError(f"answer: cannot record a value of type {type(value).__name__}")


def decode(data: Any) -> Any:
    """The value :func:`encode` wrote (dataclasses only from modules of this package)."""
    if isinstance(data, list):
        return [decode(v) for v in data]
    if not isinstance(data, dict):
        return data
    if "tuple" in data:
        return tuple(decode(v) for v in data["tuple"])
    if "dict" in data:
        return {decode(k): decode(v) for k, v in data["dict"]}
    if "fraction" in data:
        return Fraction(data["fraction"])
    if "poly" in data:
        nvars, monomials = data["poly"]
        return Poly.from_monomials(nvars, decode(monomials))
    if "dataclass" in data:
        module, _, name = data["dataclass"].partition(":")
        if not module.startswith("pipeline."):
            raise ValueError(f"dataclass: {module!r} is not a module of this package")
        cls = getattr(importlib.import_module(module), name)
        return cls(**{k: decode(v) for k, v in data["fields"].items()})
    raise ValueError(f"answer: unknown tag in {sorted(data)}")
