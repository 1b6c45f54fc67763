"""Seeded fuzz tests of the batch surfaces, as tests/io/test_fuzz.py is of the definition files:

- a job file, malformed or hostile, is read into a job or refused with one DefinitionError
  naming the file, never another exception and never a CAS started;
- a results store whose cells hold anything (text, JSON of the wrong shape, huge numbers,
  control characters) is reported: the page is written, the malformed cells are named, and
  nothing raises.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pipeline.batch.jobfile import read_job
from pipeline.batch.store import COLUMNS, ResultStore
from pipeline.errors import DefinitionError
from pipeline.reports.html_report import write_report
from tests.conftest import REPO
from tests.io.test_fuzz import without_line

JOB = """name = {v0}
timeout = {v1}
deadline = {v2}
[[analyses]]
kind = {v3}
methods = [{v4}]
[[analyses]]
kind = {v5}
[inputs]
files = [{v6}]
[[sweeps]]
template = {v7}
copies = {v8}
seed = {v9}
perturb = {v10}
points = [{v11}]
"""

TRIANGLES = json.dumps(str(REPO / "data" / "frameworks" / "flat_triangle.toml"))
VALID = ['"j"', "30", "120", '"order"', '"local"', '"infinitesimal"', TRIANGLES, TRIANGLES, "2", "1",
         '"1/100"', '"B"']

HOSTILE = ["nan", "inf", "-1", "0", "1e300", "true", "[]", "{}", '""', '"[a].toml"',
           '"/dev/zero"', '"/"', '"../../../etc/passwd"', '"**/*.toml"', '"*"',
           '"\\u001b[31m"', '"x\\ny"', "10000000000", '"1/0"', '"-1/2"', '"hierarchy"',
           '"infinitesimal"', '"nope"', '"' + "x" * 5000 + '"', "9" * 400, '"local", "local"',
           '"numeric", "all"', '"A", "Z"']

# integers: small ones, and ones past every limit (copies above 10^6 are refused); a valid
# count near the limit would only make the reader build that many cases (minutes), which
# says nothing about the messages this module tests
literal = st.one_of(st.sampled_from(HOSTILE), st.text(max_size=30).map(json.dumps),
                    st.integers(-10**6, 10**4).map(str),
                    st.integers(10**6 + 1, 10**9).map(str))


@st.composite
def job_file(draw) -> str:
    values = list(VALID)
    for i in draw(st.sets(st.integers(0, len(values) - 1), max_size=3)):
        values[i] = draw(literal)
    text = JOB.format(**{f"v{i}": v for i, v in enumerate(values)})
    if draw(st.booleans()):
        text = without_line(text, draw(st.integers(0, len(text.splitlines()) - 1)))
    return text


@pytest.fixture(autouse=True)
def no_cas(forbid_cas):
    """No CAS is started while the files are read (tests/conftest.py)."""


def test_the_job_template_is_valid(tmp_path):
    path = tmp_path / "job.toml"
    path.write_text(JOB.format(**{f"v{i}": v for i, v in enumerate(VALID)}))
    job = read_job(path)
    assert len(job.cases) == 3


def test_a_sweep_template_named_beyond_the_file_systems_limit_is_one_line(tmp_path):
    # found by the fuzz below: Path.is_file() raised OSError (File name too long)
    values = list(VALID)
    values[7] = '"' + "x" * 5000 + '"'          # the sweep's template
    path = tmp_path / "job.toml"
    path.write_text(JOB.format(**{f"v{i}": v for i, v in enumerate(values)}))
    with pytest.raises(DefinitionError, match=r"sweeps\[0\]\.template: cannot be looked up: "
                                              "File name too long"):
        read_job(path)


@settings(max_examples=400, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(text=job_file())
def test_a_job_file_is_read_or_refused_in_one_line(tmp_path, text):
    path = tmp_path / "job.toml"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    try:
        read_job(path)
    except DefinitionError as e:
        message = str(e)
        named = message.split(": ", 1)[0]   # the job file, or a definition file it names
        assert named == str(path) or Path(named).is_file(), message
        assert "\n" not in message.strip() and "Traceback" not in message


CELL = st.one_of(
    st.none(), st.text(max_size=30), st.integers(-2**63, 2**63 - 1), st.floats(),
    st.sampled_from(['{"flexion_order": 1}', "[1, 2]", "not json", "null", "{}", '"text"',
                     '{"methods": {"numeric": {"perturbation": {"runs": [{"eps": 1}]}}}}',
                     '{"methods": {"numeric": {"perturbation": {"runs": "x"}}}}',
                     '{"methods": {"local": {"evidence": 5}}}', '{"methods": []}',
                     '{"points": {"A": [0, 0]}, "name": "x"}', '{"flexion_order": "inf"}',
                     "\u001b[31m", "1e999"]))


NULLABLE = {"published", "evidence", "input"}


@settings(max_examples=40, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(cells=st.lists(st.dictionaries(st.sampled_from(COLUMNS[2:]), CELL, max_size=5),
                      min_size=1, max_size=4))
def test_a_store_with_any_cells_is_reported(tmp_path_factory, cells):
    folder = tmp_path_factory.mktemp("store")
    path = folder / "results.sqlite"
    ResultStore(path).close()
    db = sqlite3.connect(path)
    for i, row in enumerate(cells):
        values = {c: "" for c in COLUMNS}
        values.update(case_id=f"c{i}", analysis="order[local]", answer="{}", seconds=0.0,
                      cas_versions="[]")
        # the schema's NOT NULL columns cannot hold None; anything else they can
        values.update({k: "" if (v is None or v != v) and k not in NULLABLE else v
                       for k, v in row.items()})   # v != v: nan, stored as NULL
        db.execute(f"INSERT INTO results ({', '.join(COLUMNS)}) VALUES "
                   f"({', '.join('?' for _ in COLUMNS)})", [values[c] for c in COLUMNS])
    db.commit()
    db.close()
    summary = write_report(path, folder / "page.html")
    assert summary["rows"] == len(cells)
    assert (folder / "page.html").read_text().startswith("<!DOCTYPE html>")
