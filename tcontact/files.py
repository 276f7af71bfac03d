"""Writing output files so that nothing half-written is ever left where a result belongs.

Every file tcontact writes (study cases and tables, CSV exports, figures, reports) goes to a
temporary name in the same folder, is fsynced and renamed into place (``os.replace`` is
atomic on POSIX): a crash, a kill, Ctrl-C or a full disk leaves the old file (or none) and an
ignored ``.tmp-*`` file at most — never a partial one. A writer of many small files (a
study's cases) writes them with ``durable=False`` and makes a whole group durable at once
with :func:`flush_written` (one ``syncfs`` on Linux instead of an fsync a file).
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import os
import secrets
import sys
from collections.abc import Iterable
from pathlib import Path

from .errors import InvalidInputError


class FileWriteError(InvalidInputError):
    """An output file could not be written (CLI exit status 3); the message names the path."""


#: fsync each file before the rename, so a written file also survives a power cut or a kernel
#: crash (costs ~3 ms a file here); the rename alone already protects against a crash, kill or
#: Ctrl-C of the process. TCONTACT_SWEEP_FSYNC=0 turns it off.
DURABLE = os.environ.get("TCONTACT_SWEEP_FSYNC", "1") != "0"


def _file_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


#: Mode of written files: what open() would give (mkstemp alone makes them owner-only).
FILE_MODE = _file_mode()


def atomic_write_bytes(path: str | os.PathLike, data: bytes, *, durable: bool | None = None) -> Path:
    """Write ``data`` to ``path`` via a temporary file in the same folder and a rename.

    ``durable``: fsync the file before the rename (None: :data:`DURABLE`); False leaves it
    to a later :func:`flush_written`. A file-system fault (no space, no permission, a file where a folder should be) raises
    :class:`FileWriteError` naming the path and the reason; the old file, if any, stays.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FileWriteError(f"cannot write {path}: {exc.strerror or exc}") from exc
    # The temporary name is chosen before the file exists and the file is made inside the
    # try, so a KeyboardInterrupt at any point after (Ctrl-C raises it between any two
    # bytecodes) removes it; with tempfile.mkstemp it could strike between the file's creation
    # and the return of its name and leave a .tmp-* file behind (seen once in 20 Ctrl-C runs).
    tmp = path.parent / f".tmp-{secrets.token_hex(6)}{path.suffix}"
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), FILE_MODE)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            if DURABLE if durable is None else durable:
                fh.flush()
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        if not isinstance(exc, FileExistsError):  # that name is another writer's (odds 2^-48): not ours to remove
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        if isinstance(exc, OSError):
            raise FileWriteError(f"cannot write {path}: {exc.strerror or exc}") from exc
        raise
    return path


def _linux_syncfs():
    """libc's ``syncfs(fd)`` (Linux: flush one file system), or None where there is none."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        return ctypes.CDLL(None, use_errno=True).syncfs
    except (OSError, AttributeError):
        return None


_SYNCFS = _linux_syncfs()


def flush_written(paths: Iterable[str | os.PathLike]) -> None:
    """Make the files ``paths`` (written with ``durable=False``) and their renames survive a power cut.

    On Linux one ``syncfs`` of each file system that holds them (a study's folder tree is
    usually on one; measured 1.8–3 ms for 20 files against 6–11 ms for an fsync of each; it also
    waits for what other writers left unflushed there), elsewhere an fsync of each file and of
    each folder. Nothing where :data:`DURABLE` is off. An I/O error raises
    :class:`FileWriteError` naming the path.
    """
    paths = [Path(p) for p in paths]
    if not paths or not DURABLE:
        return
    if _SYNCFS is not None:
        # One syncfs per file system the files lie on (a study's folders may be links to other disks).
        folders = list(dict.fromkeys(p.parent for p in paths))
        for folder in {_device(folder): folder for folder in folders}.values():
            _sync_file_system(folder)
        return
    for path in [*paths, *dict.fromkeys(p.parent for p in paths)]:
        if path.is_dir() and os.name == "nt":
            continue  # a folder cannot be opened for fsync on Windows; its entries are in its own journal
        try:
            fd = os.open(path, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
        except OSError as exc:
            raise FileWriteError(f"cannot make {path} durable: {exc.strerror or exc}") from exc


def _device(folder: Path) -> int:
    """The file system (``st_dev``) of ``folder``; FileWriteError naming it if it cannot be reached."""
    try:
        return os.stat(folder).st_dev
    except OSError as exc:
        raise FileWriteError(f"cannot make {folder} durable: {exc.strerror or exc}") from exc


def _sync_file_system(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError as exc:
        raise FileWriteError(f"cannot make {folder} durable: {exc.strerror or exc}") from exc
    try:
        if _SYNCFS(fd) != 0:
            err = ctypes.get_errno()
            raise FileWriteError(f"cannot make {folder} durable: {os.strerror(err)}")
    finally:
        os.close(fd)


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """:func:`atomic_write_bytes` of ``text`` in UTF-8."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def save_figure_atomic(fig, path: str | os.PathLike, **savefig_kwargs) -> Path:
    """Render a matplotlib figure in memory (format from the suffix) and write it atomically."""
    path = Path(path)
    sink = io.BytesIO()
    fig.savefig(sink, format=path.suffix.lstrip(".") or "png", **savefig_kwargs)
    return atomic_write_bytes(path, sink.getvalue())
