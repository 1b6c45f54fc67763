"""``flexion report STORE``: one self-contained HTML page of a batch store.

At the top the regression table: every row whose definition carries published values
(``[expect]``: flexion order and multiplicity; ``[expect_hierarchy]``: the points and real
points of V_3) with the published and the computed values and the verdict; then a summary
(statuses, versions, histograms of the answers (flexion orders, real points of 3-RPR designs)
and of the times, drawn with matplotlib and embedded as images), then one section per case
and analysis with the drawing of the framework (embedded SVG), the numeric method's
perturbation count as a plot (cluster radius against eps; :mod:`pipeline.reports.evidence_plot`),
each for the first :data:`MAX_DRAWINGS` rows that have one, each method's answer, the
agreement, the evidence lines and the time.  Nothing is loaded from elsewhere: the page works
offline and can be mailed.

A small script at the end of the page records, in attributes of ``<body>``, how many images
the browser loaded and any script error, so that a test in a real browser (headless
Chromium) can check what a reader sees.
"""

from __future__ import annotations

import base64
import html
import io
from collections import Counter
from pathlib import Path
from typing import Any

from pipeline.batch.store import ResultStore

SCHEMA = "flexion-report/1"
MAX_DRAWINGS = 60          # framework pictures (SVG, 10-30 kB each) and evidence plots
                           # (PNG, about 40 kB) embedded, each kind
MAX_EVIDENCE_LINES = 12    # per method

_STYLE = """
body { font-family: sans-serif; margin: 2em; max-width: 70em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em 0; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: left; font-size: 0.9em; }
th { background: #eee; }
.ok { color: #176317; } .bad { color: #a11; font-weight: bold; }
section { border-top: 1px solid #ccc; margin-top: 1.5em; }
pre { background: #f6f6f6; padding: 0.5em; font-size: 0.8em; white-space: pre-wrap; }
.drawing svg { max-width: 28em; height: auto; }
"""

_CHECK_SCRIPT = """
<script>
window.addEventListener("error", function (e) {
  document.body.dataset.scriptErrors = (document.body.dataset.scriptErrors || "") + e.message + ";";
});
window.addEventListener("load", function () {
  var imgs = document.images, loaded = 0;
  for (var i = 0; i < imgs.length; i++) { if (imgs[i].complete && imgs[i].naturalWidth > 0) loaded++; }
  document.body.dataset.imagesTotal = imgs.length;
  document.body.dataset.imagesLoaded = loaded;
  document.body.dataset.svgDrawings = document.querySelectorAll(".drawing svg").length;
});
</script>
"""


def _e(x: Any) -> str:
    return "—" if x is None else html.escape(str(x))


def _png(fig: Any) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", dpi=90)
    return base64.b64encode(buf.getvalue()).decode()


def _histograms(rows: list[dict[str, Any]]) -> list[tuple[str, str]]:
    """(caption, base64 PNG) of the summary plots."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = []
    orders = Counter(str(r["answer"].get("flexion_order")) for r in rows
                     if "flexion_order" in r["answer"])
    if orders:
        fig, ax = plt.subplots(figsize=(5, 3))
        keys = sorted(orders, key=lambda k: (k == "inf", k == "None",
                                              int(k) if k.isdigit() else 0))
        ax.bar(keys, [orders[k] for k in keys], color="tab:green")
        ax.set_xlabel("flexion order")
        ax.set_ylabel("cases")
        out.append(("flexion orders of the cases", _png(fig)))
        plt.close(fig)
    real = Counter(r["answer"]["real_points"] for r in rows
                   if r["answer"].get("real_points") is not None)
    uncounted = sum(1 for r in rows if r["analysis"].startswith("hierarchy")
                    and r["answer"].get("real_points") is None)
    if real:
        fig, ax = plt.subplots(figsize=(5, 3))
        keys = sorted(real)
        ax.bar([str(k) for k in keys], [real[k] for k in keys], color="tab:purple")
        ax.set_xlabel("real points of the first finite level (3-RPR hierarchy)")
        ax.set_ylabel("designs")
        out.append((f"real points of the first finite level of the designs ({sum(real.values())}"
                    f" counted; {uncounted} without a count: no finite level, not finished or "
                    "failed, see their rows)", _png(fig)))
        plt.close(fig)
    seconds = [r["seconds"] for r in rows if r["seconds"] is not None]
    if seconds:
        fig, ax = plt.subplots(figsize=(5, 3))
        try:
            ax.hist(seconds, bins=30, color="tab:blue")
        except ValueError:   # a range too narrow for 30 bins at that magnitude
            ax.hist(seconds, bins=1, color="tab:blue")
        ax.set_xlabel("seconds per case and analysis")
        ax.set_ylabel("rows")
        out.append(("time per case", _png(fig)))
        plt.close(fig)
    return out


# (published key, answer key, label) of the values a regression row compares, per analysis
# kind: the definition's [expect] for the order, its [expect_hierarchy] for the hierarchy
# (whose V_3 counts are compared when V_3 is the first finite level)
COMPARED = {"order": (("flexion_order", "flexion_order", "order"),
                      ("multiplicity", "multiplicity", "multiplicity")),
            "hierarchy": (("v3_points", "points", "V_3 points"),
                          ("v3_real_points", "real_points", "V_3 real points"))}


def compared_values(row: dict[str, Any]) -> list[tuple[str, Any, Any]]:
    """(label, published, computed) of every published value the row's analysis computes."""
    pub, answer = row.get("published") or {}, row["answer"]
    kind = row["analysis"].split("[")[0]
    out = []
    for key, answer_key, label in COMPARED.get(kind, ()):
        if key not in pub:
            continue
        computed = answer.get(answer_key)
        if kind == "hierarchy" and answer.get("finite_level") != 3:
            computed = None
        out.append((label, pub[key], computed))
    return out


def _regression(rows: list[dict[str, Any]]) -> tuple[str, int, int]:
    """The table of rows with published values: (html, agreeing, total)."""
    lines, agree, total = [], 0, 0
    for r in rows:
        values = compared_values(r)
        if not values:
            continue
        total += 1
        same = all(str(c) == str(p) for _, p, c in values)
        agree += same
        lines.append(f"<tr><td>{_e(r['case_id'])}</td><td>{_e(r['analysis'])}</td>"
                     f"<td>{_e(', '.join(f'{lab} {p}' for lab, p, _ in values))}</td>"
                     f"<td>{_e(', '.join(f'{lab} {c}' for lab, _, c in values))}</td>"
                     f"<td class=\"{'ok' if same else 'bad'}\">{'agrees' if same else 'DIFFERS'}"
                     "</td></tr>")
    if not lines:
        return "<p>No case of this store carries published values.</p>", 0, 0
    head = ("<table id=\"regression\"><tr><th>case</th><th>analysis</th>"
            "<th>published</th><th>computed</th><th>verdict</th></tr>")
    return head + "".join(lines) + "</table>", agree, total


def _drawing(row: dict[str, Any]) -> str:
    """The framework's picture as inline SVG, or "" when it is not a framework."""
    from pipeline.api import from_dict
    from pipeline.frameworks.model import Framework
    from pipeline.reports.drawing import framework_svg

    data = row.get("input")
    if not isinstance(data, dict) or "points" not in data:
        return ""
    try:
        model = from_dict(data, row["case_id"])
        if not isinstance(model, Framework):
            return ""
        return framework_svg(model)
    except ValueError:  # a definition the analysis refused is not drawn either
        return ""


def _methods_table(evidence: dict[str, Any]) -> str:
    methods = evidence.get("methods") if isinstance(evidence, dict) else None
    if not isinstance(methods, dict):
        return ""
    rows = []
    for name, m in methods.items():
        if not isinstance(m, dict):
            rows.append(f"<tr><td>{_e(name)}</td><td colspan=\"6\">unreadable: not an object"
                        "</td></tr>")
            continue
        ev = "\n".join(str(x) for x in (m.get("evidence") or [])[:MAX_EVIDENCE_LINES])
        rows.append(f"<tr><td>{_e(name)}</td><td>{_e(m.get('status'))}</td>"
                    f"<td>{_e(m.get('flexion_order'))}</td><td>{_e(m.get('multiplicity'))}</td>"
                    f"<td>{_e(m.get('seconds'))}</td><td>{_e(m.get('backend'))}</td>"
                    f"<td><pre>{_e(ev or m.get('message', ''))}</pre></td></tr>")
    return ("<table class=\"methods\"><tr><th>method</th><th>status</th><th>order</th>"
            "<th>multiplicity</th><th>seconds</th><th>back-end</th><th>evidence</th></tr>"
            + "".join(rows) + "</table>")


def _evidence_plots(evidence: Any) -> str:
    """The numeric method's perturbation count as an embedded plot, or ""."""
    import matplotlib.pyplot as plt

    from pipeline.reports.evidence_plot import perturbation_figure

    methods = evidence.get("methods") if isinstance(evidence, dict) else None
    numeric = methods.get("numeric") if isinstance(methods, dict) else None
    data = numeric.get("perturbation") if isinstance(numeric, dict) else None
    if not isinstance(data, dict) or not data.get("runs"):
        return ""
    try:
        fig = perturbation_figure(data)
    except (KeyError, TypeError, ValueError, AttributeError) as e:
        plt.close("all")
        return (f"<p class=\"bad\">numeric method: the perturbation runs are malformed and "
                f"are not drawn ({_e(type(e).__name__)}: {_e(str(e)[:100])})</p>")
    png = _png(fig)
    plt.close(fig)
    caption = "numeric method: cluster radius against eps"
    return (f"<figure class=\"evidence\"><img alt=\"{caption}\" "
            f"src=\"data:image/png;base64,{png}\"><figcaption>{caption}</figcaption></figure>")


def html_report(store_path: str | Path) -> tuple[str, dict[str, Any]]:
    """The page (module docstring) and a summary for ``--json``."""
    with ResultStore(store_path, read_only=True) as store:
        rows = store.rows()
    statuses = Counter(r["status"] for r in rows)
    versions = sorted({r["flexion_version"] for r in rows})
    cas = sorted({v for r in rows for v in r["cas_versions"]})
    table, agree, total = _regression(rows)
    parts = [f"<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>flexion report: "
             f"{_e(store_path)}</title><style>{_STYLE}</style></head><body>",
             f"<h1>flexion report</h1><p>store <code>{_e(store_path)}</code>: {len(rows)} "
             f"rows; statuses {_e(dict(sorted(statuses.items())))}; flexion "
             f"{_e(', '.join(versions))}; {_e('; '.join(cas))}</p>",
             f"<h2>Published versus computed</h2><p>{agree} of {total} agree.</p>", table,
             "<h2>Summary</h2>"]
    for caption, png in _histograms(rows):
        parts.append(f"<figure><img alt=\"{_e(caption)}\" src=\"data:image/png;base64,{png}\">"
                     f"<figcaption>{_e(caption)}</figcaption></figure>")
    drawn = plotted = 0
    parts.append("<h2>Cases</h2>")
    for r in rows:
        svg = plot = ""
        if drawn < MAX_DRAWINGS:
            svg = _drawing(r)
            drawn += bool(svg)
        if plotted < MAX_DRAWINGS:
            plot = _evidence_plots(r.get("evidence"))
            plotted += bool(plot)
        answer = ", ".join(f"{k} {v}" for k, v in r["answer"].items())
        seconds = "? s" if r["seconds"] is None else f"{r['seconds']:.3f} s"
        unreadable = (f"; <b class=\"bad\">unreadable: {_e(', '.join(r['unreadable']))}</b>"
                      if r.get("unreadable") else "")
        parts.append(
            f"<section><h3>{_e(r['case_id'])} &mdash; {_e(r['analysis'])}</h3>"
            f"<p>status <b class=\"{'ok' if r['status'] == 'ok' else 'bad'}\">"
            f"{_e(r['status'])}</b>; {_e(answer)}; {seconds}{unreadable}"
            + (f"; error: {_e(r['error'][:300])}" if r["error"] else "") + "</p>"
            + (f"<div class=\"drawing\">{svg}</div>" if svg else "") + plot
            + _methods_table(r.get("evidence")) + "</section>")
    if drawn == MAX_DRAWINGS:
        parts.append(f"<p>Drawings are embedded for the first {MAX_DRAWINGS} framework cases "
                     "only.</p>")
    parts.append(_CHECK_SCRIPT + "</body></html>")
    from pipeline import __version__

    summary = {"schema": SCHEMA, "version": __version__, "store": str(store_path),
               "rows": len(rows),
               "by_status": dict(sorted(statuses.items())), "published": total,
               "agree": agree, "drawings": drawn, "evidence_plots": plotted}
    return "".join(parts), summary


class OutputIsNotAPage(ValueError):
    """The page would overwrite the store, its companion files or another database."""


def write_report(store_path: str | Path, output: str | Path) -> dict[str, Any]:
    """Write the page to ``output`` (through a temporary file in the same folder, renamed
    when complete); the summary with the output's path.  ``output`` may not be the store, its
    ``-wal``, ``-shm`` or ``.lock`` file, or any SQLite database (:class:`OutputIsNotAPage`):
    the page never replaces results."""
    from pipeline.batch.store import SQLITE_MAGIC
    from pipeline.io.values import write_atomically

    store, out = Path(store_path).resolve(), Path(output).resolve()
    companions = {store} | {Path(str(store) + x) for x in ("-wal", "-shm", ".lock")}
    if out in companions:
        raise OutputIsNotAPage(f"{output} is the store or one of its files; choose another "
                               "file for the page")
    if out.is_file():
        with open(out, "rb") as f:
            if f.read(len(SQLITE_MAGIC)) == SQLITE_MAGIC:
                raise OutputIsNotAPage(f"{output} is an SQLite database, not a page; it is "
                                       "left as it is")
    page, summary = html_report(store_path)
    write_atomically(out, page)
    return dict(summary, output=str(output))

