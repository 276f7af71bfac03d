"""Guards of a study folder: one run owns it, damaged files are found, settings are not mixed.

- **Lock.** A run that writes takes ``DIR/.lock`` (created with ``O_EXCL``, holding the
  owner's pid, host and start time). A second run into the same folder stops with exit
  status 3 naming the owner. A lock whose pid no longer runs on this host is stale: it is
  replaced, with a notice. A lock from another host cannot be checked: the message says
  how to remove it.
- **Damaged files.** A case file that is not a JSON list of rows of that case, or a fields
  file that is not a readable NPZ archive, does not count as done: it is set aside as
  ``<name>.damaged`` with a notice naming it, and the case is computed again.
- **Settings.** A folder that holds another study (its ``study.json`` differs) is refused
  unless the caller passes ``overwrite`` (CLI: ``--overwrite``); then the previous
  ``results.parquet`` is kept as ``results.previous.parquet`` and a notice says so.
- **Read-only.** A folder that cannot be written is fine for a finished study: nothing is
  rewritten and the tables are read back.

Notices are :class:`StudyFolderWarning` warnings (the CLI prints them on stderr).
"""

from __future__ import annotations

import json
import os
import socket
import time
import warnings
import zipfile
from pathlib import Path

from ..errors import InvalidInputError

LOCK_NAME = ".lock"
DAMAGED_SUFFIX = ".damaged"


class StudyFolderError(InvalidInputError):
    """The study folder cannot be used as asked (CLI exit status 3); the message names the path."""


class StudyFolderWarning(UserWarning):
    """Something in the study folder was repaired or replaced (printed on stderr by the CLI)."""


def check_folder(root: Path) -> None:
    """Refuse a path that exists but is not a folder, or whose parent is a file."""
    for path in (root, *root.parents):
        if path.exists():
            if not path.is_dir():
                raise StudyFolderError(f"{path} is a file, not a folder: give another --out for the study")
            return


def is_writable(root: Path) -> bool:
    """True where files can be created in ``root`` (or in its nearest existing parent)."""
    for path in (root, *root.parents):
        if path.exists():
            return os.access(path, os.W_OK | os.X_OK)
    return False


def pid_alive(pid: int) -> bool:
    """True if a process ``pid`` runs on this host (signal 0 probes without sending)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class FolderLock:
    """The lock file of a study folder; :meth:`release` removes it (only if still ours)."""

    def __init__(self, root: Path):
        self.path = root / LOCK_NAME
        self.owner = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.time()}
        self.held = False

    def acquire(self) -> None:
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                self._clear_if_stale()
                continue
            with os.fdopen(fd, "w") as fh:
                json.dump(self.owner, fh)
            self.held = True
            return
        raise StudyFolderError(f"cannot take the lock {self.path}: it keeps reappearing")

    def _clear_if_stale(self) -> None:
        try:
            owner = json.loads(self.path.read_text() or "{}")
            pid, host = int(owner["pid"]), str(owner["host"])
        except FileNotFoundError:
            return
        except (ValueError, KeyError, TypeError):
            pid, host = -1, socket.gethostname()  # unreadable: a crash while writing it
        if host != socket.gethostname():
            raise StudyFolderError(
                f"study folder {self.path.parent} is in use by process {pid} on host {host!r}; "
                f"if no run is active there, delete {self.path}"
            )
        if pid > 0 and pid_alive(pid):
            raise StudyFolderError(
                f"study folder {self.path.parent} is in use by another run (process {pid}); "
                "wait for it to finish or give another --out"
            )
        warnings.warn(
            f"removing the stale lock {self.path} of process {pid}, which no longer runs",
            StudyFolderWarning,
            stacklevel=3,
        )
        self.path.unlink(missing_ok=True)

    def release(self) -> None:
        if not self.held:
            return
        self.held = False
        try:
            owner = json.loads(self.path.read_text())
        except (FileNotFoundError, ValueError):
            return
        if owner.get("pid") == self.owner["pid"] and owner.get("host") == self.owner["host"]:
            self.path.unlink(missing_ok=True)


def case_file_problem(path: Path) -> str | None:
    """Why the case file ``path`` is not a complete result, or None if it is one."""
    try:
        rows = json.loads(path.read_bytes())
    except (OSError, ValueError) as exc:
        return f"not readable JSON ({exc.__class__.__name__})"
    if not isinstance(rows, list) or not rows:
        return "not a list of result rows"
    for row in rows:
        if not isinstance(row, dict) or row.get("case_id") != path.stem:
            return f"holds rows of another case or no case id (expected {path.stem!r})"
        if "method" not in row or "status" not in row:
            return "rows lack the method or status column"
    return None


def fields_file_problem(path: Path) -> str | None:
    """Why the NPZ ``path`` cannot be read back, or None if it can."""
    try:
        with zipfile.ZipFile(path) as archive:
            bad = archive.testzip()
    except (OSError, zipfile.BadZipFile) as exc:
        return f"not a readable NPZ archive ({exc.__class__.__name__})"
    return None if bad is None else f"member {bad!r} is damaged"


def set_aside(path: Path, reason: str, writable: bool) -> None:
    """Rename a damaged file to ``<name>.damaged`` (so its case runs again), with a notice."""
    if not writable:
        raise StudyFolderError(f"{path} is damaged ({reason}) and the folder is read-only: cannot recompute it")
    target = path.with_name(path.name + DAMAGED_SUFFIX)
    os.replace(path, target)
    warnings.warn(
        f"{path} is damaged ({reason}): kept as {target.name}, the case is computed again",
        StudyFolderWarning,
        stacklevel=3,
    )


#: Keys of a study definition that label or present results but do not change them.
PRESENTATION_KEYS = frozenset({"name", "output"})


def different_keys(old: dict, new: dict) -> list[str]:
    """Top-level keys whose values differ between two study definitions, labels aside.

    A new name (or other output options) keeps the same cases and numbers, so it is not
    "another study"; any other key is.
    """
    keys = (set(old) | set(new)) - PRESENTATION_KEYS
    return sorted(k for k in keys if old.get(k) != new.get(k))


def read_definition(path: Path) -> dict | None:
    """The stored study definition, or None where there is none or it is unreadable."""
    try:
        value = json.loads(path.read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError):
        warnings.warn(f"{path} is unreadable: it is replaced by this study's definition", StudyFolderWarning,
                      stacklevel=3)
        return None
    return value if isinstance(value, dict) else None
