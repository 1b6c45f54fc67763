"""A seeded fuzz test of the three definition-file readers: malformed, huge and hostile files
either load (and give a polynomial system) or are refused with exactly one line naming the
file; never another exception, never longer than a few seconds, never a CAS started while
reading (the readers must not run one)."""

from __future__ import annotations

import json
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pipeline.api import load, polynomial_system
from pipeline.errors import DefinitionError
from pipeline.linkages.system import NotAlgebraic

FRAMEWORK = """name = {v0}
dimension = {v1}
bars = [["A", "B"], ["B", "C"], ["A", "C"], [{v2}, "D"]]
pinned = ["A", "B"]
equations = [{v3}]
[points]
A = [0, {v4}]
B = [{v5}, 0]
C = ["1/2", {v6}]
D = [{v7}, 1]
[derived]
M = {v8}
"""

LINKAGE = """name = {v0}
parameters = [{v1}]
[[joints]]
screw = [0, 0, 1, 0, {v2}, 0]
between = ["B4", {v3}]
[[joints]]
screw = [0, 0, 1, 0, {v4}, {v5}]
between = ["B1", "B2"]
[[joints]]
type = "revolute"
axis = [0, 0, {v6}]
point = [{v7}, 0, 0]
between = ["B2", "B3"]
[[joints]]
screw = [0, 0, 1, 0, 0, 0]
between = ["B3", {v8}]
"""

CSPACE = """name = {v0}
variables = ["x", {v1}]
equations = [{v2}, "x*y - {v3}"]
point = [{v4}, {v5}]
[expect]
source = {v6}
delta_loc = {v7}
c_space_singularity = {v8}
"""

VALID = {
    FRAMEWORK: ['"t"', "2", '"C"', '"x_C - 1/2"', "0", "1", '"sqrt(3)/2"', "2", '"(A + B)/2"'],
    LINKAGE: ['"l"', '"L"', '"-L"', '"B1"', '"-2*L"', "0", "1", "1", '"B4"'],
    CSPACE: ['"c"', '"y"', '"y^2 - x^3"', "0", "0", "0", '"by hand"', "0", "false"],
}

HOSTILE = [
    "nan", "inf", "-inf", "1e300", "-0.0", "2.0", "true", "[]", "{}", '""', '" "',
    '"1/0"', '"sqrt(-1)"', '"sqrt(-2)/2"', '"0^0"', '"2^65"', '"2^-1"', '"x_A"', '"alpha"',
    '"gen"', '"p(1)"', '"a"', '"z1"', '"q(1)"', '"(("', '"))"', '"1 +"', '"sqrt"', '"sqrt()"',
    '"' + "(" * 600 + "1" + ")" * 600 + '"', '"' + "(" * 200 + "1" + ")" * 200 + '"',
    '"((((2^64)^64)^64)^64)^64"', '"((x + y + 1)^64)^64"', '"' + "9" * 5000 + '"',
    "9" * 5000, "9" * 1200, '"' + " + ".join(["1"] * 1500) + '"', '"' + "-" * 2000 + '1"',
    '"sqrt(2) + sqrt(3) + sqrt(5) + sqrt(7) + sqrt(11)"',
    '"sqrt(2) + sqrt(3) + sqrt(5) + sqrt(7) + sqrt(11) + sqrt(13)"',
    '"' + "sqrt(1 + " * 12 + "2" + ")" * 12 + '"', '"x\\ny"', '"\\u001b[31mred"',
    '"\\u0661\\u0662"', '"١٢"', '"A"', '"B"', '"M"', '"A" , "B"', "-1", "0", "10", "3",
    '"abc\\u0000"', "[1, 2]", '[[1]]', '"' + "x" * 200 + '"',
]

literal = st.one_of(
    st.sampled_from(HOSTILE),
    st.text(max_size=40).map(json.dumps),  # any string, TOML-escaped like JSON
    st.integers(min_value=-10**12, max_value=10**12).map(str),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
)


@st.composite
def definition_file(draw) -> str:
    template = draw(st.sampled_from(list(VALID)))
    values = list(VALID[template])
    for i in draw(st.sets(st.integers(0, len(values) - 1), max_size=3)):
        values[i] = draw(literal)
    text = template.format(**{f"v{i}": v for i, v in enumerate(values)})
    mutation = draw(st.sampled_from(["none", "none", "bom", "insert", "delete", "line"]))
    if mutation == "bom":
        text = "\ufeff" + text
    elif mutation == "insert":
        pos = draw(st.integers(0, len(text)))
        text = text[:pos] + draw(st.text(min_size=1, max_size=5)) + text[pos:]
    elif mutation == "delete":
        pos = draw(st.integers(0, len(text) - 1))
        text = text[:pos] + text[pos + draw(st.integers(1, 20)):]
    elif mutation == "line":
        text = without_line(text, draw(st.integers(0, len(text.splitlines()) - 1)))
    return text


def without_line(text: str, k: int) -> str:
    """``text`` without its line ``k`` (a key or a table header lost)."""
    lines = text.splitlines()
    del lines[k]
    return "\n".join(lines) + "\n"


@pytest.fixture(autouse=True)
def no_cas(forbid_cas):
    """No CAS is started while the files are read (tests/conftest.py)."""


def test_the_templates_are_valid(tmp_path):
    for template, values in VALID.items():
        path = tmp_path / "valid.toml"
        path.write_text(template.format(**{f"v{i}": v for i, v in enumerate(values)}))
        load(path)


@settings(max_examples=2000, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(text=definition_file())
def test_a_definition_file_loads_or_gets_one_line(tmp_path, text):
    path = tmp_path / "fuzz.toml"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    start = time.perf_counter()
    try:
        model = load(path)
        try:
            polynomial_system(model)
        except NotAlgebraic:
            pass  # symbolic parameters or a helical joint: the order needs numbers
    except DefinitionError as e:
        message = str(e)
        assert "\n" not in message and "\r" not in message, message
        assert message.startswith(str(path) + ":"), message
        assert all(c.isprintable() for c in message), message
    assert time.perf_counter() - start < 5.0
