"""Crash-safe study folder: every finished case is stored at once, atomically.

Layout of a study folder ``DIR``::

    DIR/study.json              the resolved study definition (railway units)
    DIR/cases/<case_id>.json    the rows of one finished case (the commit marker)
    DIR/fields/<case_id>.npz    its pressure fields (mm, MPa; arrays [iy, ix])
    DIR/results.parquet         all rows (columns: :mod:`tcontact.casework.columns`) of the study's finished cases, one per case, method and patch
    DIR/results.csv             the same table as CSV (on request)
    DIR/plots/*.png             summaries against the swept parameter

Every file is written to a temporary name in the same folder and renamed into place
(``os.replace`` is atomic on POSIX), so a crash, a kill or Ctrl-C leaves either the old
file, the new file or an ignored ``.tmp-*`` file — never a half-written result. The
fields are stored before the rows, so a case counts as done only when both exist.

Durability against a power cut is kept by groups (:meth:`StudyStore.write_cases`): the
fields files of a group of finished cases are written, flushed to the disk together
(:func:`tcontact.files.flush_written`), then their rows are written, and those reach the
disk with the next group's flush or :meth:`StudyStore.flush` at the end of a run. A cut
loses at most the rows of the last group, whose cases run again; it never leaves rows whose
fields are missing. (A fsync of every file cost the 210-case study of
``benchmarks/bench_small.py`` 0.35–0.65 s of the driver's wall time.)
"""

from __future__ import annotations

import contextlib
import functools
import io
import json
import math
import os
import warnings
from collections.abc import Iterable, Iterator
from pathlib import Path

import numpy as np

from ..casework.cases import CaseResult
from ..casework.columns import COLUMN_NAMES, COLUMNS
from ..files import atomic_write_bytes, flush_written
from .folder import (
    FolderLock,
    StudyFolderError,
    StudyFolderWarning,
    case_file_problem,
    check_folder,
    different_keys,
    fields_file_problem,
    is_writable,
    read_definition,
    set_aside,
)


@functools.lru_cache(maxsize=1)
def _schema():
    import pyarrow as pa

    return pa.schema([(name, getattr(pa, kind)()) for name, kind in COLUMNS])


def rows_table(rows: list[dict]):
    """A pyarrow Table of ``rows`` in the fixed :data:`COLUMNS` schema (unknown keys dropped, non-finite floats null).

    Built by pyarrow's JSON reader from one line per row (:func:`json_row`): pyarrow's
    conversion of Python lists (``Table.from_pydict``, ``pa.array``) imports pandas wherever it
    is installed, 0.16–0.17 s at the end of every study here (the bench extra brings pandas),
    and its JSON reader does not (the same table: ``tests/test_sweep.py``).
    """
    import pyarrow.json as pajson

    schema = _schema()
    if not rows:
        return schema.empty_table()
    lines = [json.dumps(json_row(row)).encode() for row in rows]
    # A block must hold whole lines; rows are a few kB.
    read = pajson.ReadOptions(block_size=max(1 << 20, 2 * max(map(len, lines))))
    parse = pajson.ParseOptions(explicit_schema=schema, unexpected_field_behavior="ignore")
    return pajson.read_json(io.BytesIO(b"\n".join(lines)), read_options=read, parse_options=parse)


#: Columns of integers: a float of an integral value there (7.0, a count computed in floats) is
#: stored as the integer, which pyarrow's JSON reader requires (``Table.from_pydict`` took it).
INTEGER_COLUMNS = frozenset(name for name, kind in COLUMNS if kind == "int64")


def json_row(row: dict) -> dict:
    """The columns of ``row`` (:data:`COLUMN_NAMES`, missing ones null) as plain JSON values."""
    out = {}
    for name in COLUMN_NAMES:
        value = _json_value(row.get(name))
        if name in INTEGER_COLUMNS and isinstance(value, float) and value.is_integer():
            value = int(value)
        out[name] = value
    return out


def _json_value(value):
    """Plain JSON values (numpy scalars to Python, non-finite floats to null)."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_rows_csv(rows: list[dict], path: str | os.PathLike) -> Path:
    """Write dict rows as CSV (atomically): every key of every row a column, in first-seen
    order (the unit is in each key); lists joined by ';', None as an empty cell."""
    import csv

    keys: list[str] = []
    for row in rows:
        keys += [k for k in row if k not in keys]
    sink = io.StringIO(newline="")
    writer = csv.DictWriter(sink, fieldnames=keys)
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ";".join(map(str, v)) if isinstance(v, (list, tuple)) else v for k, v in row.items()})
    atomic_write_bytes(Path(path), sink.getvalue().encode())
    return Path(path)


def parquet_bytes(table) -> bytes:
    import pyarrow.parquet as pq

    sink = io.BytesIO()
    pq.write_table(table, sink)
    return sink.getvalue()


class StudyStore:
    """The study folder: which cases are done, storing a finished case, the tables.

    Only the driver process writes (workers return their results to it), and only the run
    that holds the folder's lock (:meth:`run`; see :mod:`tcontact.sweep.folder`). A folder
    that cannot be written is opened read-only: a finished study is read back from it.
    """

    def __init__(self, root: str | os.PathLike):
        self.root = Path(root)
        check_folder(self.root)
        self.writable = is_writable(self.root)
        self.cases_dir = self.root / "cases"
        self.fields_dir = self.root / "fields"
        self.plots_dir = self.root / "plots"
        #: Case files written by :meth:`write_cases` and not yet flushed to the disk.
        self.unflushed: list[Path] = []
        if self.writable:
            for d in (self.root, self.cases_dir, self.fields_dir):
                try:
                    d.mkdir(parents=True, exist_ok=True)
                except OSError as exc:
                    raise StudyFolderError(f"cannot make the study folder {d}: {exc.strerror or exc}") from exc

    @contextlib.contextmanager
    def run(self, definition: dict, overwrite: bool = False) -> Iterator[StudyStore]:
        """Own the folder for one run of the study ``definition``; see the module doc.

        Takes the folder's lock first (a writable folder), then refuses
        (:class:`StudyFolderError`) a folder that holds another study unless ``overwrite``.
        """
        lock = FolderLock(self.root)
        if self.writable:
            lock.acquire()
        try:
            self._adopt(json.loads(json.dumps(definition)), overwrite)
            yield self
        finally:
            try:
                self.flush()
            finally:
                lock.release()

    def _adopt(self, definition: dict, overwrite: bool) -> None:
        """Check the stored definition against ``definition`` and store the new one."""
        stored = read_definition(self.root / "study.json")
        changed = different_keys(stored, definition) if stored is not None else []
        if changed:
            keys = ", ".join(changed)
            if not self.writable:
                raise StudyFolderError(
                    f"the study folder {self.root} is read-only and holds another study (different {keys}): "
                    "give another --out"
                )
            if not overwrite:
                raise StudyFolderError(
                    f"{self.root} holds another study (different {keys}): its results table would be "
                    "replaced; pass --overwrite to replace it (the old table is kept as "
                    "results.previous.parquet) or give another --out"
                )
            previous = self.root / "results.parquet"
            if previous.is_file():
                os.replace(previous, self.root / "results.previous.parquet")
            warnings.warn(
                f"{self.root} held another study (different {keys}): its results table is kept as "
                "results.previous.parquet and replaced by this study's",
                StudyFolderWarning,
                stacklevel=4,
            )
        if self.writable and stored != definition:
            self.write_study(definition)

    def require_writable(self, pending: int) -> None:
        """Refuse to compute ``pending`` cases into a read-only folder."""
        if pending and not self.writable:
            raise StudyFolderError(
                f"the study folder {self.root} is read-only and {pending} case(s) are not stored yet: "
                "make it writable or give another --out"
            )

    def case_path(self, case_id: str) -> Path:
        return self.cases_dir / f"{case_id}.json"

    def field_path(self, case_id: str) -> Path:
        return self.fields_dir / f"{case_id}.npz"

    def done_ids(self) -> set[str]:
        """Ids of the cases stored completely and readable.

        Temporary files are not results; a damaged case or fields file is set aside (with a
        notice) so that its case runs again (:mod:`tcontact.sweep.folder`).
        """
        done = set()
        for path in sorted(self.cases_dir.glob("*.json")):
            if path.name.startswith("."):
                continue
            problem = case_file_problem(path)
            fields = self.field_path(path.stem)
            if problem is None and fields.exists():
                problem_fields = fields_file_problem(fields)
                if problem_fields is not None:
                    set_aside(fields, problem_fields, self.writable)
                    problem = "its fields file was damaged"
            if problem is not None:
                set_aside(path, problem, self.writable)
                continue
            done.add(path.stem)
        return done

    def is_done(self, case_id: str) -> bool:
        return self.case_path(case_id).is_file()

    def write_case(self, result: CaseResult) -> None:
        """Store one finished case durably (:meth:`write_cases` of one, then :meth:`flush`)."""
        self.write_cases([result])
        self.flush()

    def write_cases(self, results: Iterable[CaseResult]) -> None:
        """Store finished cases: every fields file, one flush to the disk, then the rows (the marker of a done case).

        The rows written here reach the disk at the next call's flush or at :meth:`flush`.
        """
        results = list(results)
        fields_files = []
        for result in results:
            if result.fields:
                sink = io.BytesIO()
                np.savez_compressed(sink, **result.fields)
                fields_files.append(atomic_write_bytes(self.field_path(result.case_id), sink.getvalue(), durable=False))
        # Rows on the disk whose fields are not would be a done case without its fields.
        self.flush(fields_files)
        for result in results:
            # JSON, not Parquet, per case: 0.1 ms instead of ~5 ms for a one-row table; the types
            # come back from the fixed schema when the table is built.
            rows = [json_row(row) for row in result.rows]
            self.unflushed.append(atomic_write_bytes(self.case_path(result.case_id), json.dumps(rows).encode(), durable=False))

    def flush(self, written: Iterable[Path] = ()) -> None:
        """Make ``written`` and every case file written since the last flush survive a power cut (:func:`flush_written`)."""
        flush_written([*self.unflushed, *written])
        self.unflushed = []

    def read_case(self, case_id: str) -> list[dict]:
        """The stored rows of one case."""
        with open(self.case_path(case_id), "rb") as fh:
            return json.load(fh)

    def read_rows(self, case_ids: Iterable[str] | None = None):
        """The stored rows of ``case_ids`` (all stored cases if None) as one pyarrow Table."""
        ids = sorted(self.done_ids()) if case_ids is None else [c for c in case_ids if self.is_done(c)]
        return rows_table([row for c in ids for row in self.read_case(c)])

    def read_fields(self, case_id: str) -> dict[str, np.ndarray]:
        """The pressure arrays of one case (empty if it has none)."""
        path = self.field_path(case_id)
        if not path.is_file():
            return {}
        with np.load(path) as data:
            return {k: data[k] for k in data.files}

    def write_tables(self, case_ids: list[str], csv: bool = False):
        """Write results.parquet (and results.csv) for ``case_ids`` in that order; returns the table."""
        import pyarrow.csv as pacsv

        table = self.read_rows(case_ids)
        if not self.writable:
            return table  # a finished study in a read-only folder: read back, nothing rewritten
        atomic_write_bytes(self.root / "results.parquet", parquet_bytes(table))
        if csv:
            sink = io.BytesIO()
            pacsv.write_csv(table, sink)
            atomic_write_bytes(self.root / "results.csv", sink.getvalue())
        return table

    def write_study(self, definition: dict) -> None:
        atomic_write_bytes(self.root / "study.json", (json.dumps(definition, indent=1) + "\n").encode())
