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


class StoreError(Exception):
    """The store cannot be used: damaged, not a flexion store, in use by another batch, or
    not writable; the message says which, in one sentence."""


#: the bytes every SQLite database file starts with
SQLITE_MAGIC = b"SQLite format 3\x00"


class ResultStore:
    """The SQLite store at ``path``.

    Written (the default): created with its tables if missing, and locked for this process
    (``flock`` on ``PATH.lock``, released when the store is closed or the process ends), so
    that a second ``flexion batch`` on the same ``--out`` is refused instead of replacing the
    first one's rows.  ``read_only``: opened without writing anything (``flexion report``;
    also on a read-only file system).  Either way the file is checked before use (SQLite's
    ``quick_check``, and the columns of ``results``): a damaged or foreign file is a
    :class:`StoreError`, never a traceback later.
    """

    def __init__(self, path: str | Path, *, read_only: bool = False) -> None:
        self.path = Path(path)
        self._lock_fd = -1
        try:
            if read_only:
                self._db = _connect_read_only(self.path)
            else:
                self.path.parent.mkdir(parents=True, exist_ok=True)
                self._lock()
                self._db = sqlite3.connect(str(self.path), timeout=30)
                self._db.execute("PRAGMA journal_mode=WAL")
                self._db.executescript(_SCHEMA)
            self._check()
        except sqlite3.Error as e:
            self.close()
            raise StoreError(f"cannot be used as a results store ({_sqlite_words(e)})") from None
        except BaseException:
            self.close()
            raise

    def _lock(self) -> None:
        import fcntl
        import os

        lock = str(self.path) + ".lock"
        try:
            self._lock_fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        except OSError as e:
            raise StoreError(f"cannot create its lock file {lock} ({e.strerror})") from None
        try:
            fcntl.flock(self._lock_fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(self._lock_fd, 32, 0).decode(errors="replace").strip()
            os.close(self._lock_fd)
            self._lock_fd = -1
            raise StoreError("is in use by another flexion batch"
                             + (f" (process {holder})" if holder.isdigit() else "")
                             + ": wait for it to finish, or choose another --out") from None
        os.ftruncate(self._lock_fd, 0)
        os.pwrite(self._lock_fd, f"{os.getpid()}\n".encode(), 0)

    def _check(self) -> None:
        verdict = self._db.execute("PRAGMA quick_check").fetchone()
        if not verdict or verdict[0] != "ok":
            raise StoreError(f"is damaged (SQLite's quick_check: {verdict[0] if verdict else '?'})"
                             "; the rows that can still be read are not trusted: start a new "
                             "--out")
        columns = {r[1] for r in self._db.execute("PRAGMA table_info(results)")}
        if not columns:
            raise StoreError("holds no table 'results': not a flexion batch store")
        missing = sorted(set(COLUMNS) - columns)
        if missing:
            raise StoreError(f"has a table 'results' without the column(s) "
                             f"{', '.join(missing)}: not a flexion batch store")

    def close(self) -> None:
        import os

        db = getattr(self, "_db", None)
        if db is not None:
            db.close()
            self._db = None
        if self._lock_fd >= 0:
            os.close(self._lock_fd)   # releases the flock
            self._lock_fd = -1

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
        """Every row, ordered by case and analysis, its JSON columns parsed.  A cell that is
        not what the column holds (not JSON, a list where an object belongs, text in
        ``seconds``) is replaced by its column's empty value, and the row's ``unreadable``
        lists those columns: a report shows the row and says what could not be read."""
        cols = [c for c in columns if c in COLUMNS]
        out = []
        for values in self._db.execute(f"SELECT {', '.join(cols)} FROM results "
                                       "ORDER BY case_id, analysis"):
            row = dict(zip(cols, values))
            bad = []
            for c, (kinds, empty) in _CELL_KINDS.items():
                if c not in row:
                    continue
                value = row[c]
                if c in _JSON_COLUMNS and isinstance(value, str):
                    try:
                        value = json.loads(value)
                    except ValueError:
                        value = _BAD
                if value is _BAD or (value is None and empty is not None) or (
                        value is not None and not isinstance(value, kinds)) or (
                        isinstance(value, bool) and c == "seconds"):
                    bad.append(c)
                    value = empty
                row[c] = value
            if isinstance(row.get("cas_versions"), list) and not all(
                    isinstance(v, str) for v in row["cas_versions"]):
                bad.append("cas_versions")
                row["cas_versions"] = [str(v) for v in row["cas_versions"]]
            if isinstance(row.get("seconds"), float) and not 0 <= row["seconds"] < 1e12:
                bad.append("seconds")   # nan, inf, negative or absurd
                row["seconds"] = None
            row["unreadable"] = bad
            out.append(row)
        return out


_BAD = object()
_JSON_COLUMNS = ("cas_versions", "answer", "published", "evidence", "input")
#: what each checked column holds once read, and what stands for a cell that does not
_CELL_KINDS: dict[str, tuple[Any, Any]] = {
    "cas_versions": (list, []), "answer": (dict, {}), "published": (dict, None),
    "evidence": (dict, None), "input": (dict, None), "seconds": ((int, float), None),
    "status": (str, "?"), "error": (str, ""), "case_id": (str, "?"), "analysis": (str, "?"),
    "flexion_version": (str, "?")}


def _connect_read_only(path: Path) -> sqlite3.Connection:
    """A connection that writes nothing; on a read-only file system (where SQLite cannot
    create the WAL's shared-memory file) the file is opened as immutable."""
    from urllib.parse import quote

    if not path.is_file():
        raise StoreError("no store there (flexion batch --out writes one)")
    with open(path, "rb") as f:
        if f.read(len(SQLITE_MAGIC)) != SQLITE_MAGIC:
            raise StoreError("is not an SQLite database: not a flexion batch store")
    uri = f"file:{quote(str(path.resolve()))}"
    db = sqlite3.connect(f"{uri}?mode=ro", uri=True, timeout=30)
    try:
        db.execute("SELECT COUNT(*) FROM sqlite_master").fetchone()
        return db
    except sqlite3.OperationalError:
        db.close()
        return sqlite3.connect(f"{uri}?mode=ro&immutable=1", uri=True, timeout=30)


def _sqlite_words(e: sqlite3.Error) -> str:
    """SQLite's message, said for a user."""
    text = str(e)
    if "not a database" in text or "malformed" in text:
        return f"{text}: the file is damaged or not a store"
    return text
