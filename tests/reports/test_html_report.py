"""``flexion report``: the page of a batch store, checked as text and in a real browser
(headless Chromium, the Debian package that ``./dev test`` installs).

Expected values: the published flexion orders are those of the data files (cited there); the
page must show one regression row per row with published values, every image loaded, one
drawing per framework case, a plot of the numeric method's evidence for every square system
(the four-bar is a mechanism: fewer equations than unknowns, no perturbation count), and no
script error."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import textwrap

import pytest

from pipeline.batch.jobfile import read_job
from pipeline.batch.run import run_batch
from pipeline.batch.store import ResultStore
from tests.conftest import REPO, needs_phcpy, needs_singular, validate_json

FRAMEWORKS = REPO / "data" / "frameworks"


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    job = tmp / "job.toml"
    job.write_text(textwrap.dedent(f"""
        [[analyses]]
        kind = "order"
        methods = ["local", "numeric"]
        [inputs]
        files = ["{FRAMEWORKS}/triangle.toml", "{FRAMEWORKS}/flat_triangle.toml",
                 "{FRAMEWORKS}/square_four_bar.toml"]
        [[sweeps]]
        template = "{FRAMEWORKS}/flat_triangle.toml"
        copies = 2
        perturb = "1/10"
        points = ["B"]
        """))
    path = tmp / "out" / "results.sqlite"
    with ResultStore(path) as s:
        run_batch(read_job(job), s, workers=1)
    return path


@needs_singular
@needs_phcpy
def test_page_has_the_regression_table_and_every_case(store, run_cli):
    out = store.with_name("page.html")
    code, stdout, _ = run_cli("report", store.parent, "--html", out, "--json")
    assert code == 0
    summary = json.loads(stdout)
    validate_json(summary, "report")
    assert (summary["rows"], summary["published"], summary["agree"]) == (5, 3, 3)
    # every case but the four-bar, whose system is not square (no perturbation count)
    assert summary["evidence_plots"] == 4
    page = out.read_text()
    table = page[page.index('<table id="regression">'):]
    table = table[:table.index("</table>")]
    assert table.count("<tr>") == 1 + 3 and table.count("agrees") == 3
    for name in ("triangle.toml", "flat_triangle.toml", "square_four_bar.toml", "#0.1"):
        assert name in page
    assert not re.search(r'(src|href)="(https?:|//)', page)   # nothing loaded from elsewhere


@needs_singular
@needs_phcpy
def test_page_in_headless_chromium(store, tmp_path):
    browser = shutil.which("chromium")
    if browser is None:
        if os.environ.get("FLEXION_REQUIRE_BROWSER"):
            pytest.fail("chromium is missing: scripts/setup.sh --test installs it")
        pytest.skip("chromium is not installed (./dev test installs it)")
    from pipeline.reports.html_report import write_report

    page = tmp_path / "page.html"
    write_report(store, page)
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=5000"]
    dom = subprocess.run([browser, *flags, "--dump-dom", page.as_uri()], capture_output=True,
                         text=True, timeout=120, check=True).stdout
    body = re.search(r"<body([^>]*)>", dom).group(1)
    attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', body))
    assert int(attrs["images-total"]) >= 2 + 4    # the summary plots and the evidence plots
    assert attrs["images-loaded"] == attrs["images-total"]
    assert int(attrs["svg-drawings"]) == 5                    # every case is a framework
    assert "script-errors" not in attrs
    assert 'id="regression"' in dom and dom.count("agrees") == 3
    shot = tmp_path / "page.png"
    subprocess.run([browser, *flags, "--window-size=1200,1600", f"--screenshot={shot}",
                    page.as_uri()], capture_output=True, timeout=120, check=True)
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_missing_or_bad_store(tmp_path, run_cli):
    code, _, err = run_cli("report", tmp_path / "nothing")
    assert code == 2 and "no store there" in err
    bad = tmp_path / "results.sqlite"
    bad.write_text("not a database" * 100)
    code, _, err = run_cli("report", bad)
    assert code == 2 and err == f"flexion: {bad}: is not an SQLite database: not a flexion batch store\n"
