"""The results store: one SQLite database per study, one row per finished trial.

Rows are committed in one transaction per finished batch (write-ahead log, synchronous
commits), so a run killed at any moment, even by SIGKILL, keeps every batch that had
finished and loses only the batch in flight; the next ``study run`` computes exactly the
missing trials. A database belongs to one spec (its ``spec_hash``): opening it with a
different spec is refused instead of mixing results.
"""

from __future__ import annotations

import csv
import json
import sqlite3
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from uniplan import checks as _checks
from uniplan.errors import InputError
from uniplan.study.spec import StudySpec

__all__ = ["ResultStore", "StoreMismatchError", "TrialRow"]

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS conditions (
    idx INTEGER PRIMARY KEY, key TEXT UNIQUE NOT NULL, world TEXT NOT NULL,
    source TEXT NOT NULL, plan TEXT NOT NULL, detail TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS trials (
    condition INTEGER NOT NULL REFERENCES conditions(idx), trial INTEGER NOT NULL,
    offset INTEGER NOT NULL, steps INTEGER, reached INTEGER NOT NULL,
    visited INTEGER NOT NULL, PRIMARY KEY (condition, trial)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS batches (
    id INTEGER PRIMARY KEY, condition INTEGER NOT NULL, first_trial INTEGER NOT NULL,
    n INTEGER NOT NULL, steps_executed INTEGER NOT NULL, seconds REAL NOT NULL,
    finished REAL NOT NULL, executor TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS hits (
    condition INTEGER NOT NULL, trial INTEGER NOT NULL, hit INTEGER NOT NULL,
    PRIMARY KEY (condition, trial)) WITHOUT ROWID;
"""
# ``hits`` holds the digit position at which a trial reached X_G only where it is not
# offset + steps (feedback plans read digits that are no steps); blind plans add nothing.

_COLUMNS = ("world", "source", "plan", "trial", "offset", "steps", "reached", "visited")


class StoreMismatchError(InputError):
    """The database holds results of a different spec."""


@dataclass(frozen=True)
class TrialRow:
    """One finished trial: ``steps`` is None when the goal was not reached in budget.

    ``hit``: the digit position at which the trial reached X_G when it is not
    ``offset + steps`` (a feedback plan's), else None; see :attr:`hit_position`.
    """

    condition: int
    trial: int
    offset: int
    steps: int | None
    reached: bool
    visited: int
    hit: int | None = None

    @property
    def hit_position(self) -> int | None:
        """The digit position at which the trial reached X_G (None if it did not): trials
        with the same one have merged into one walk (the bootstrap's cluster key)."""
        if not self.reached:
            return None
        return self.hit if self.hit is not None else self.offset + self.steps

    def window_end(self, max_steps: int, digits_per_step: int = 1) -> int:
        """The digit after the last one the trial read: its hit position, or for a trial
        stopped by the budget ``offset + digits_per_step * max_steps``."""
        hit = self.hit_position
        return hit if hit is not None else self.offset + digits_per_step * max_steps


class ResultStore:
    """SQLite store of a study's trials (WAL mode, atomic batch commits)."""

    def __init__(self, path: str | Path, spec: StudySpec) -> None:
        self.path = Path(path)
        self.spec = spec
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"{self.path}: cannot create its folder ({exc.strerror})") from None
        reason = _checks.path_os_error(self.path)
        if reason is not None:
            raise InputError(f"{self.path}: cannot open the results database ({reason})")
        try:
            self._db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=FULL")
            self._db.executescript(_SCHEMA)
        except sqlite3.DatabaseError as exc:
            raise InputError(f"{self.path}: not a uniplan results database ({exc})") from None
        self._claim()

    @classmethod
    def open_existing(cls, path: str | Path) -> ResultStore:
        """Open a store without a spec in hand (for report/export): rebuild the spec."""
        from uniplan.study.spec import spec_from_json

        path = Path(path)
        if not _checks.path_is_file(path):
            raise InputError(f"{path}: results database not found")
        try:
            db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
            row = db.execute("SELECT value FROM meta WHERE key='spec'").fetchone()
            db.close()
        except sqlite3.DatabaseError as exc:
            raise InputError(f"{path}: not a uniplan results database ({exc})") from None
        if row is None:
            raise InputError(f"{path}: not a uniplan results database (no spec recorded)")
        return cls(path, spec_from_json(json.loads(row[0])))

    def _claim(self) -> None:
        """Record the spec in a new database, or check that it matches the stored one."""
        with self._transaction() as db:
            row = db.execute("SELECT value FROM meta WHERE key='spec_hash'").fetchone()
            if row is None:
                meta = {
                    "spec_hash": self.spec.spec_hash,
                    "spec": json.dumps(self.spec.to_json(), sort_keys=True),
                    "name": self.spec.name,
                    "created": str(time.time()),
                }
                db.executemany("INSERT INTO meta VALUES (?, ?)", meta.items())
                for c in self.spec.conditions:
                    detail = json.dumps(
                        {"world": c.world.spec, "plan": c.plan.__dict__}, sort_keys=True
                    )
                    db.execute(
                        "INSERT INTO conditions VALUES (?, ?, ?, ?, ?, ?)",
                        (c.index, c.key, c.world.name, c.source, c.plan.label, detail),
                    )
            elif row[0] != self.spec.spec_hash:
                name = db.execute("SELECT value FROM meta WHERE key='name'").fetchone()
                raise StoreMismatchError(
                    f"{self.path} holds results of study {name[0]!r} with spec hash {row[0]}, "
                    f"not of this spec (hash {self.spec.spec_hash}); refusing to mix them: "
                    "use another --db or delete the file"
                )

    def check_world_files(self) -> None:
        """Refuse when a world file of the study changed since its trials were stored.

        Every world given as a file carries the SHA-256 of its content in the stored spec
        (``file_sha256``, part of the spec hash, so resuming on a changed file is refused
        too); redrawing runs on another world would print impossible numbers.

        Raises
        ------
        StoreMismatchError
            Naming the world, its file and both hashes (or that the file is gone).
        """
        import hashlib

        for world in self.spec.worlds:
            if world.file_sha256 is None:
                continue
            try:
                now = hashlib.sha256(Path(world.spec).read_bytes()).hexdigest()
            except OSError as exc:
                raise StoreMismatchError(
                    f"{self.path}: world {world.name!r} file {world.spec} cannot be read "
                    f"({exc.strerror}); the stored trials were run on it"
                ) from None
            if now != world.file_sha256:
                raise StoreMismatchError(
                    f"{self.path}: world {world.name!r} file {world.spec} changed since its "
                    f"trials were stored (sha256 {world.file_sha256[:12]}... stored, "
                    f"{now[:12]}... now); restore the file or run the study again"
                )

    def _transaction(self):
        return _Transaction(self._db)

    # ------------------------------------------------------------------ writing
    def add_batch(
        self, rows: Sequence[TrialRow], seconds: float = 0.0, executor: str = "local"
    ) -> int:
        """Commit a finished batch's rows (and its timing) in one transaction.

        Several ``study run`` processes may work on one store at once: a trial another
        process stored first is kept (``INSERT OR IGNORE``) and read back, and must equal
        this one (trials are deterministic), so the processes share the work safely.

        Returns
        -------
        int
            The number of rows that were new to the store.

        Raises
        ------
        StoreMismatchError
            If a stored trial differs from the same trial computed here.
        """
        if not rows:
            return 0
        steps_executed = sum(r.steps if r.reached else self.spec.max_steps for r in rows)
        values = [
            (r.condition, r.trial, r.offset, r.steps, int(r.reached), r.visited) for r in rows
        ]
        with self._transaction() as db:
            before = db.total_changes
            db.executemany("INSERT OR IGNORE INTO trials VALUES (?, ?, ?, ?, ?, ?)", values)
            inserted = db.total_changes - before
            if inserted < len(values):
                self._check_same(db, values)
            moved = [
                (r.condition, r.trial, r.hit_position)
                for r in rows
                if r.reached and r.hit_position != r.offset + r.steps
            ]
            db.executemany("INSERT OR IGNORE INTO hits VALUES (?, ?, ?)", moved)
            db.execute(
                "INSERT INTO batches (condition, first_trial, n, steps_executed, seconds, "
                "finished, executor) VALUES (?, ?, ?, ?, ?, ?, ?)",
                (
                    rows[0].condition,
                    min(r.trial for r in rows),
                    len(rows),
                    steps_executed,
                    seconds,
                    time.time(),
                    executor,
                ),
            )
        return inserted

    def _check_same(self, db: sqlite3.Connection, values: list[tuple]) -> None:
        """Every row of ``values`` as stored now equals ``values`` (else another spec ran)."""
        for value in values:
            stored = db.execute(
                "SELECT condition, trial, offset, steps, reached, visited FROM trials "
                "WHERE condition=? AND trial=?",
                value[:2],
            ).fetchone()
            if tuple(stored) != tuple(value):
                raise StoreMismatchError(
                    f"{self.path}: condition {value[0]} trial {value[1]} is stored as {stored} "
                    f"by another run, computed here as {value}; refusing to mix them"
                )

    # ------------------------------------------------------------------ reading
    def done_trials(self, condition: int) -> set[int]:
        """The trial numbers already stored for condition index ``condition``."""
        cur = self._db.execute("SELECT trial FROM trials WHERE condition=?", (condition,))
        return {t for (t,) in cur}

    def count(self) -> int:
        """The number of trial rows stored, over all conditions."""
        return self._db.execute("SELECT COUNT(*) FROM trials").fetchone()[0]

    def rows(self, condition: int | None = None) -> list[TrialRow]:
        """Rows sorted by (condition, trial): the canonical order of every export."""
        sql = (
            "SELECT t.condition, t.trial, t.offset, t.steps, t.reached, t.visited, h.hit "
            "FROM trials t LEFT JOIN hits h ON h.condition = t.condition AND h.trial = t.trial"
        )
        args: tuple = ()
        if condition is not None:
            sql += " WHERE t.condition=?"
            args = (condition,)
        cur = self._db.execute(sql + " ORDER BY t.condition, t.trial", args)
        return [TrialRow(c, t, o, s, bool(r), v, h) for c, t, o, s, r, v, h in cur]

    def timing(self) -> dict[str, float]:
        """Compute seconds and steps executed, summed over all stored batches."""
        sec, steps, n = self._db.execute(
            "SELECT COALESCE(SUM(seconds),0), COALESCE(SUM(steps_executed),0), COUNT(*) "
            "FROM batches"
        ).fetchone()
        return {"seconds": float(sec), "steps_executed": int(steps), "batches": int(n)}

    def table(self) -> list[dict]:
        """All rows as dicts with world/source/plan names (for CSV, Parquet, JSON)."""
        conds = {c.index: c for c in self.spec.conditions}
        out = []
        for r in self.rows():
            c = conds[r.condition]
            out.append(
                {
                    "world": c.world.name,
                    "source": c.source,
                    "plan": c.plan.label,
                    "trial": r.trial,
                    "offset": r.offset,
                    "steps": r.steps,
                    "reached": r.reached,
                    "visited": r.visited,
                }
            )
        return out

    # ------------------------------------------------------------------ export
    def export_csv(self, path: str | Path) -> Path:
        """Write :meth:`table` as CSV (steps empty where not reached); return the path.

        Parent folders are created as needed.
        """
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=_COLUMNS)
            writer.writeheader()
            for row in self.table():
                writer.writerow({**row, "steps": "" if row["steps"] is None else row["steps"]})
        return path

    def export_parquet(self, path: str | Path) -> Path:
        """Write :meth:`table` as Parquet, the spec's JSON in its metadata; return the path.

        Raises
        ------
        InputError
            If pyarrow is not installed.
        """
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            msg = "Parquet export needs pyarrow: pip install 'uniplan[parquet]'"
            raise InputError(msg) from None
        rows = self.table()
        columns = {k: [r[k] for r in rows] for k in _COLUMNS}
        schema = pa.schema(
            [
                ("world", pa.string()),
                ("source", pa.string()),
                ("plan", pa.string()),
                ("trial", pa.int64()),
                ("offset", pa.int64()),
                ("steps", pa.int64()),
                ("reached", pa.bool_()),
                ("visited", pa.int64()),
            ]
        )
        table = pa.table(columns, schema=schema)
        table = table.replace_schema_metadata(
            {"uniplan_spec": json.dumps(self.spec.to_json(), sort_keys=True)}
        )
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        pq.write_table(table, path)
        return path

    def close(self) -> None:
        """Close the SQLite connection."""
        self._db.close()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class _Transaction:
    """BEGIN IMMEDIATE ... COMMIT (ROLLBACK on error) on an autocommit connection."""

    def __init__(self, db: sqlite3.Connection) -> None:
        self.db = db

    def __enter__(self) -> sqlite3.Connection:
        try:
            self.db.execute("BEGIN IMMEDIATE")  # waits up to the connection's timeout
        except sqlite3.OperationalError as exc:
            raise InputError(
                f"results database busy: another process held it too long ({exc})"
            ) from None
        return self.db

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.db.execute("COMMIT")
        else:
            self.db.execute("ROLLBACK")
