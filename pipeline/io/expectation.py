"""The ``[expect]`` table of framework and manipulator files: the published flexion order or
multiplicity of the configuration, with its citation."""

from __future__ import annotations

from typing import Any

from pipeline.errors import DefinitionError
from pipeline.frameworks.model import ClassicalExpectation, Expectation, RigidityExpectation

EXPECT_KEYS = {"flexion_order", "multiplicity", "source", "note", "timeout"}


def read_expectation(file: str, raw: Any, key: str = "expect") -> Expectation | None:
    """The ``[expect]`` table (or the table named ``key``, e.g. ``expect_bar_joint``) of a
    definition file: published values for the regression suite, with their citation
    (``source``, required)."""
    if raw is None:
        return None
    _check_table(file, raw, key, EXPECT_KEYS)
    order = raw.get("flexion_order")
    if order is not None and not (order == "inf" or (isinstance(order, int) and not isinstance(order, bool) and order >= 0)):
        raise DefinitionError(file, f"{key}.flexion_order", f'must be a non-negative integer or "inf", got {order!r}')
    mult = raw.get("multiplicity")
    if mult is not None and not (isinstance(mult, int) and not isinstance(mult, bool) and mult >= 1):
        raise DefinitionError(file, f"{key}.multiplicity", f"must be a positive integer, got {mult!r}")
    if isinstance(order, int) and mult is not None and order != mult - 1:
        raise DefinitionError(file, key, f"flexion_order {order} is not multiplicity {mult} minus 1")
    if order == "inf" and mult is not None:
        raise DefinitionError(file, key, 'a multiplicity cannot go with flexion_order "inf"')
    if order is None and mult is not None:
        order = mult - 1
    source = _source(file, raw, key)
    limit = raw.get("timeout")
    if limit is not None and (isinstance(limit, bool) or not isinstance(limit, (int, float))
                              or not 0 < limit <= 3600):
        raise DefinitionError(file, f"{key}.timeout", f"must be a number of seconds in (0, 3600], "
                                                      f"got {limit!r}")
    return Expectation(order, mult, source, None if limit is None else float(limit))


RIGIDITY_KEYS = {"infinitesimally_rigid", "prestress_stable", "second_order_rigid", "source",
                 "note"}


def read_rigidity_expectation(file: str, raw: Any) -> RigidityExpectation | None:
    """The ``[expect_rigidity]`` table of a framework file: published verdicts of
    ``flexion infinitesimal`` (true or false each; a key left out is not stated), with their
    citation (``source``, required)."""
    key = "expect_rigidity"
    if raw is None:
        return None
    _check_table(file, raw, key, RIGIDITY_KEYS)
    values = {}
    for name in ("infinitesimally_rigid", "prestress_stable", "second_order_rigid"):
        v = raw.get(name)
        if v is not None and not isinstance(v, bool):
            raise DefinitionError(file, f"{key}.{name}", f"must be true or false, got {v!r}")
        values[name] = v
    return RigidityExpectation(source=_source(file, raw, key), **values)


def read_classical_expectation(file: str, raw: Any) -> ClassicalExpectation | None:
    """The ``[expect_classical]`` table: ``sequence = [[k, n], ...]`` (n an integer or
    ``"inf"``: Stachel's (k, n)-flexes, n the largest order for that k) and ``source``."""
    key = "expect_classical"
    if raw is None:
        return None
    _check_table(file, raw, key, {"sequence", "source", "note"})
    seq = raw.get("sequence")
    if not isinstance(seq, list) or not seq:
        raise DefinitionError(file, f"{key}.sequence", "must be a list of pairs [k, n]")
    pairs = []
    for i, pair in enumerate(seq):
        ok = (isinstance(pair, list) and len(pair) == 2 and isinstance(pair[0], int)
              and not isinstance(pair[0], bool) and pair[0] >= 1
              and (pair[1] == "inf" or (isinstance(pair[1], int) and not isinstance(pair[1], bool)
                                        and pair[1] >= pair[0])))
        if not ok:
            raise DefinitionError(file, f"{key}.sequence[{i}]",
                                  f'must be [k, n] with 1 <= k <= n or n = "inf", got {pair!r}')
        pairs.append((pair[0], pair[1]))
    return ClassicalExpectation(tuple(pairs), _source(file, raw, key))


def _check_table(file: str, raw: Any, key: str, allowed: set[str]) -> None:
    """``raw`` must be a table (TOML) whose keys are all in ``allowed``."""
    if not isinstance(raw, dict):
        raise DefinitionError(file, key, "must be a table")
    unknown = sorted(set(raw) - allowed)
    if unknown:
        raise DefinitionError(file, f"{key}.{unknown[0]}",
                              f"unknown key (allowed: {', '.join(sorted(allowed))})")


def _source(file: str, raw: dict, key: str) -> str:
    """The required citation ``source`` of an expectation table."""
    source = raw.get("source")
    if not isinstance(source, str) or not source.strip():
        raise DefinitionError(file, f"{key}.source", "published values need a citation")
    return source
