"""The transcript of back-end calls (pipeline.backends.transcript): values survive the JSON
round trip with their types, errors are replayed as the same error, nested calls belong to
the outer one, and a replay that strays from the recording is refused."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pipeline.backends.runner import CasCrash, CasError, CasTimeout
from pipeline.backends.singular import ConeData
from pipeline.backends.transcript import (
    TranscriptMismatch,
    decode,
    encode,
    recording,
    replaying,
    taped,
)

scalars = (st.none() | st.booleans() | st.integers() | st.text(max_size=5)
           | st.floats(allow_nan=False, allow_infinity=False)
           | st.fractions(max_denominator=50))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=3)
                      | st.lists(inner, max_size=3).map(tuple)
                      | st.dictionaries(st.integers() | st.text(max_size=3), inner, max_size=3),
                      max_leaves=12)


def _same(a, b) -> bool:
    """Equal with the same types all the way down (1 == True == 1.0 is not enough)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict):
        return list(a) == list(b) and all(_same(a[k], b[k]) for k in a)
    return a == b


@given(values)
def test_a_value_comes_back_with_its_types_through_json(value):
    again = decode(json.loads(json.dumps(encode(value))))
    assert _same(again, value)


def test_a_dataclass_of_the_package_comes_back_equal():
    cone = ConeData(2, ("x(1)", "x(2)^2"), 1, 1, ((1, 1, False, ("x(1)",)),), False, True)
    assert decode(json.loads(json.dumps(encode(cone)))) == cone


def test_only_this_packages_dataclasses_are_read_back():
    with pytest.raises(ValueError, match="not a module of this package"):
        decode({"dataclass": "os:PathLike", "fields": {}})
    with pytest.raises(TypeError, match="cannot record"):
        encode(object())


@taped("test.inner")
def _inner(x):
    return x + 1


@taped("test.outer")
def _outer(x):
    if x < 0:
        raise CasTimeout("Singular", f"no answer for {x} within 1 s")
    return (_inner(x), Fraction(x, 3))


def test_calls_and_errors_are_recorded_and_replayed_in_order():
    with recording() as calls:
        assert _outer(3) == (4, Fraction(1))
        with pytest.raises(CasTimeout):
            _outer(-1)
    # the inner call is part of the outer one
    assert [c["call"] for c in calls] == ["test.outer", "test.outer"]
    assert calls[1]["error"] == {"class": "CasTimeout", "backend": "Singular",
                                 "message": "no answer for -1 within 1 s"}
    with replaying(json.loads(json.dumps(calls))):
        assert _outer(3) == (4, Fraction(1))         # the recorded answer: nothing is run
        with pytest.raises(CasTimeout, match="no answer for -1") as e:
            _outer(-1)
        assert isinstance(e.value, CasError) and e.value.backend == "Singular"


def test_a_call_with_other_arguments_than_recorded_is_refused():
    # the same call asked another question: the recording is stale
    with recording() as calls:
        _outer(3)
    assert "arguments" in calls[0]
    with pytest.raises(TranscriptMismatch, match="with other arguments than the transcript's"):
        with replaying(calls):
            _outer(4)


def test_a_replay_that_strays_is_refused():
    with recording() as calls:
        _outer(1)
    with pytest.raises(TranscriptMismatch, match="called test.inner, the transcript has "
                                                 "test.outer"):
        with replaying(calls):
            _inner(1)
    with pytest.raises(TranscriptMismatch, match="used 0 of the 1"):
        with replaying(calls):
            pass
    with pytest.raises(ValueError, match="not a back-end error class"):
        with replaying([{"call": "test.outer", "error": {"class": "ValueError",
                                                         "backend": "x", "message": "m"}}]):
            _outer(1)


def test_outside_a_transcript_the_function_is_itself():
    assert _outer(6) == (7, Fraction(2))
    with pytest.raises(CasTimeout):
        _outer(-2)
    assert CasCrash("Singular", "x").kind == "crash"
