"""The results store of ``flexion batch``: one SQLite file, one row per case and analysis.

Each row is written in its own transaction as soon as its result arrives (SQLite in WAL
mode), so a run killed at any moment loses nothing already finished; ``--resume`` skips
every (case, analysis) whose row holds the same input hash (the case data, the analysis and
its time limit), and redoes the rest.  Columns of ``results``:

``case_id``, ``analysis`` (the key), ``input_hash``, ``flexion_version``, ``cas_versions``
(JSON list), ``status``, ``answer`` (JSON object: the few keys of the answer),
``published`` (JSON: the definition's ``[expect]`` values, or null), ``evidence`` (JSON: the
command's ``--json`` object), ``input`` (JSON: the case's definition data, as analysed),
``seconds``, ``error``, ``worker``
(host name), ``finished_at`` (UTC, ISO 8601).  Table ``runs`` records each run of the
command: when, how many workers, the scheduler, and its counts.
"""

from __future__ import annotations

import json
import sqlite3
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Iterable

COLUMNS = ("case_id", "analysis", "input_hash", "flexion_version", "cas_versions", "status",
           "answer", "published", "evidence", "input", "seconds", "error", "worker",
           "finished_at")
# the columns that do not depend on when or where a case ran (a resumed run and an
# uninterrupted one agree on these)
CONTENT_COLUMNS = ("case_id", "analysis", "input_hash", "flexion_version", "status", "answer",
                   "published", "input")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS results (
    case_id TEXT NOT NULL, analysis TEXT NOT NULL, input_hash TEXT NOT NULL,
    flexion_version TEXT NOT NULL, cas_versions TEXT NOT NULL, status TEXT NOT NULL,
    answer TEXT NOT NULL, published TEXT, evidence TEXT, input TEXT, seconds REAL NOT NULL,
    error TEXT NOT NULL,
    worker TEXT NOT NULL, finished_at TEXT NOT NULL,
    PRIMARY KEY (case_id, analysis));
CREATE TABLE IF NOT EXISTS runs (
    run_id INTEGER PRIMARY KEY AUTOINCREMENT, job TEXT NOT NULL, started_at TEXT NOT NULL,
    finished_at TEXT, workers INTEGER, scheduler TEXT, cases INTEGER, done INTEGER,
    skipped INTEGER, failed INTEGER);
"""


def _json_or_none(value: Any) -> str | None:
    return None if value is None else json.dumps(value, sort_keys=True, default=str)


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


class ResultStore:
    """The SQLite store at ``path`` (created with its tables if missing)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._db = sqlite3.connect(str(self.path), timeout=30)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.executescript(_SCHEMA)

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> "ResultStore":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def count(self) -> int:
        return self._db.execute("SELECT COUNT(*) FROM results").fetchone()[0]

    def done_hashes(self, exclude_status: str = "") -> dict[tuple[str, str], str]:
        """(case_id, analysis) -> input hash of every stored row (but those of status
        ``exclude_status``)."""
        return {(c, a): h for c, a, h in
                self._db.execute("SELECT case_id, analysis, input_hash FROM results "
                                 "WHERE status != ?", (exclude_status,))}

    def statuses(self, keys: set[tuple[str, str]]) -> set[str]:
        """The statuses of the rows of these (case_id, analysis) pairs."""
        return {s for c, a, s in self._db.execute(
            "SELECT case_id, analysis, status FROM results") if (c, a) in keys}

    def put(self, row: dict[str, Any]) -> None:
        """Write one result (replacing an older row of the same case and analysis) in its
        own transaction."""
        values = dict(row, finished_at=row.get("finished_at") or _now(),
                      cas_versions=json.dumps(row.get("cas_versions", [])),
                      answer=json.dumps(row.get("answer", {}), sort_keys=True),
                      published=_json_or_none(row.get("published")),
                      evidence=_json_or_none(row.get("evidence")),
                      input=_json_or_none(row.get("input")))
        with self._db:
            self._db.execute(f"INSERT OR REPLACE INTO results ({', '.join(COLUMNS)}) VALUES "
                             f"({', '.join('?' for _ in COLUMNS)})", [values[c] for c in COLUMNS])

    def start_run(self, job: str, workers: int | None, scheduler: str | None, cases: int) -> int:
        with self._db:
            cur = self._db.execute("INSERT INTO runs (job, started_at, workers, scheduler, cases)"
                                   " VALUES (?, ?, ?, ?, ?)", (job, _now(), workers, scheduler,
                                                               cases))
        return int(cur.lastrowid)

    def finish_run(self, run_id: int, done: int, skipped: int, failed: int) -> None:
        with self._db:
            self._db.execute("UPDATE runs SET finished_at = ?, done = ?, skipped = ?, failed = ?"
                             " WHERE run_id = ?", (_now(), done, skipped, failed, run_id))

    def rows(self, columns: Iterable[str] = COLUMNS) -> list[dict[str, Any]]:
        """Every row (JSON columns parsed), ordered by case and analysis."""
        cols = [c for c in columns if c in COLUMNS]
        out = []
        for values in self._db.execute(f"SELECT {', '.join(cols)} FROM results "
                                       "ORDER BY case_id, analysis"):
            row = dict(zip(cols, values))
            for c in ("cas_versions", "answer", "published", "evidence", "input"):
                if c in row and row[c] is not None:
                    row[c] = json.loads(row[c])
            out.append(row)
        return out
