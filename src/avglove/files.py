"""Every file avglove writes: atomic writes, the record a failed run removes, and the output folder's checks.

- :func:`atomic_write_bytes`, :func:`atomic_write_text`: a temporary file beside the target, flushed,
  then renamed, so that a reader sees the old file or the new one, never a part;
- :func:`recording_writes`, :class:`WrittenPaths`: what a run created, so that a failed run removes
  exactly that (and never a finished run's files);
- :func:`make_folder`, :func:`remove_partial_writes`: folders made on the way, and what an interrupted
  write left;
- :func:`check_output_dir` and :func:`output_lock`: an ``--out`` folder checked before any work, and held
  by one run at a time.

This module loads no numerical library.
"""

from __future__ import annotations

import errno
import json
import os
import secrets
import socket
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import AvgloveError

__all__ = [
    "atomic_write_bytes",
    "atomic_write_text",
    "WrittenPaths",
    "recording_writes",
    "make_folder",
    "remove_partial_writes",
    "check_output_dir",
    "LOCK",
    "output_lock",
]


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically: a temporary file beside it, flushed, then renamed.

    A reader (or a run killed mid-write) sees the old file or the new one, never a part.

    Parameters
    ----------
    path : path
        The file written.
    data : bytes
        Its content.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> atomic_write_bytes(folder / "a.bin", b"\\x00\\x01").read_bytes()
    b'\\x00\\x01'
    """
    target = Path(path)
    make_folder(target.parent)
    existed = os.path.lexists(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    if not existed:
        for record in _RECORDS:
            record.files.append(target)
    return target


@dataclass
class WrittenPaths:
    """The files and folders this process created while a :func:`recording_writes` block ran.

    Attributes
    ----------
    files : list of Path
        Files written by :func:`atomic_write_bytes` that did not exist before.
    folders : list of Path
        Folders made by :func:`make_folder`.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> (root / "theirs.txt").write_text("kept") and None
    >>> with recording_writes() as written:
    ...     _ = atomic_write_text(root / "run" / "ours.txt", "removed")
    >>> written.remove()
    >>> sorted(p.name for p in root.iterdir())
    ['theirs.txt']
    """

    files: list[Path] = field(default_factory=list)
    folders: list[Path] = field(default_factory=list)

    def remove(self) -> None:
        """Remove the files, then the folders that are empty (deepest first); nothing else is touched."""
        for file in reversed(self.files):
            try:
                file.unlink()
            except OSError:
                pass
        self.remove_empty_folders()

    def remove_empty_folders(self) -> None:
        """Remove the folders made that stayed empty (deepest first): what an interrupted run leaves, its files
        (a checkpoint) kept."""
        for folder in sorted(self.folders, key=lambda p: len(p.parts), reverse=True):
            try:
                folder.rmdir()  # only an empty folder: another program's files keep it
            except OSError:
                pass


_RECORDS: list[WrittenPaths] = []


@contextmanager
def recording_writes(record: WrittenPaths | None = None) -> Iterator[WrittenPaths]:
    """Record the files and folders created inside the block (a failed run removes exactly those).

    Parameters
    ----------
    record : WrittenPaths, optional
        Where to record (a new one by default).

    Yields
    ------
    WrittenPaths
        What was created, with :meth:`WrittenPaths.remove`.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> with recording_writes() as written:
    ...     _ = atomic_write_text(root / "a.txt", "x")
    >>> [p.name for p in written.files]
    ['a.txt']
    """
    record = record if record is not None else WrittenPaths()
    _RECORDS.append(record)
    try:
        yield record
    finally:
        _RECORDS.remove(record)


def make_folder(path: str | os.PathLike[str]) -> Path:
    """Make ``path`` and its missing parents, recording the ones made (see :func:`recording_writes`).

    Parameters
    ----------
    path : path
        The folder.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> with recording_writes() as written:
    ...     _ = make_folder(root / "a" / "b")
    >>> [p.name for p in written.folders]
    ['a', 'b']
    """
    folder = Path(path)
    missing = []
    ancestor = folder
    while not os.path.lexists(ancestor) and ancestor != ancestor.parent:
        missing.append(ancestor)
        ancestor = ancestor.parent
    for made in reversed(missing):
        try:
            made.mkdir()
        except FileExistsError:
            continue
        for record in _RECORDS:
            record.folders.append(made)
    if not folder.is_dir():
        folder.mkdir(parents=True, exist_ok=True)  # raises what the system says
    return folder


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def remove_partial_writes(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove what interrupted atomic writes left in ``folder`` (their ``.NAME.*.tmp`` files).

    A run killed between creating a temporary file and renaming it leaves
    such a file; resuming calls this first. Returns the paths removed.

    Parameters
    ----------
    folder : path
        The folder cleaned (not its sub-folders).

    Returns
    -------
    list of Path
        The files removed.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / ".summary.json.x1y2.tmp").write_text("partial")
    >>> [p.name for p in remove_partial_writes(folder)]
    ['.summary.json.x1y2.tmp']
    """
    target = Path(folder)
    if not target.is_dir():
        return []
    removed = []
    for path in sorted(target.glob(".*.tmp")):
        if path.is_file():
            path.unlink(missing_ok=True)
            removed.append(path)
    return removed


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically (see :func:`atomic_write_bytes`).

    Parameters
    ----------
    path : path
        The file written.
    text : str
        Its content.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> atomic_write_text(folder / "a.txt", "done").read_text()
    'done'
    """
    return atomic_write_bytes(path, text.encode("utf-8"))


def check_output_dir(path: str | os.PathLike[str], option: str = "--out") -> Path:
    """Check that ``path`` is, or can be made, a writable folder; leave nothing behind.

    The folders missing below the nearest existing one are made and a file
    is created in the deepest, then all of it is removed again: what the
    operating system refuses (no such device, a read-only or virtual file
    system, a name too long) is found here, before any work.

    Parameters
    ----------
    path : path
        The folder.
    option : str, default "--out"
        The option that named it, as messages give it.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    AvgloveError
        Naming the path and why it cannot be written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp()) / "new" / "run"
    >>> check_output_dir(folder) == folder, folder.exists()
    (True, False)
    """
    text = os.fspath(path)
    if not text or "\0" in text:
        raise AvgloveError(f"{option} {text!r} is not allowed: give a folder name")
    target = Path(text)
    made: list[Path] = []
    try:
        if target.exists() and not target.is_dir():
            raise AvgloveError(f"{option} {text!r} exists and is not a folder")
        missing = []
        ancestor = target
        while not ancestor.exists():
            missing.append(ancestor)
            ancestor = ancestor.parent
        if not ancestor.is_dir():
            raise AvgloveError(f"{option} {text!r} cannot be created: {str(ancestor)!r} is not a folder")
        for folder in reversed(missing):
            folder.mkdir()
            made.append(folder)
        fd, probe = tempfile.mkstemp(prefix=".avglove-probe.", dir=target)
        os.close(fd)
        os.unlink(probe)
    except OSError as error:
        raise AvgloveError(f"{option} {text!r} cannot be written: {error.strerror or error}") from None
    finally:
        for folder in reversed(made):
            try:
                folder.rmdir()
            except OSError:
                pass
    return target


LOCK = ".avglove.lock"
"""The file that marks an output folder as being written by a running command."""


@contextmanager
def output_lock(out: str | None, command: str) -> Iterator[None]:
    """Hold ``--out``'s lock while the block runs: a second run on the same folder is refused.

    The lock is a file (:data:`LOCK`) holding the running command's process id, host and command line. One
    left by a run that was killed (its process is gone from this host) is taken over.

    Parameters
    ----------
    out : str or None
        The ``--out`` folder (None: nothing to lock).
    command : str
        The command, as the message names it.

    Yields
    ------
    None
        While the lock is held.

    Raises
    ------
    AvgloveError
        Naming the run that holds the folder.

    Examples
    --------
    >>> import tempfile
    >>> folder = tempfile.mkdtemp()
    >>> with output_lock(folder, "avglove optimize"):
    ...     with output_lock(folder, "avglove optimize"):
    ...         pass
    Traceback (most recent call last):
    ...
    avglove.errors.AvgloveError: --out ... is being written by another avglove run (avglove optimize, process ...
    """
    if out is None:
        yield
        return
    try:
        lock = make_folder(out) / LOCK
    except (OSError, ValueError):  # not a folder that can be made: the command's own checks say why
        yield
        return
    mine = {"pid": os.getpid(), "host": socket.gethostname(), "command": command, "started": time.time()}
    for _ in range(2):
        try:
            taken = _take_lock(lock, mine)
        except OSError:  # a folder we cannot write: the command's own checks say why
            yield
            return
        if taken:
            break
        holder = _lock_holder(lock)
        if holder is not None and _alive(holder, mine["host"]):
            raise AvgloveError(
                f"--out {out!r} is being written by another avglove run ({holder.get('command', '?')}, "
                f"process {holder.get('pid', '?')} on {holder.get('host', '?')}, started {_since(holder)}): wait "
                f"for it or give another folder; if that run is gone, delete {str(lock)!r} and run again"
            )
        try:  # a killed run's lock (or an unreadable one): take it over
            os.unlink(lock)
        except FileNotFoundError:
            pass
        except IsADirectoryError:
            raise AvgloveError(
                f"--out {out!r}: its lock {str(lock)!r} is a folder, not a lock file: remove it and run again"
            ) from None
        except OSError as error:
            raise AvgloveError(
                f"--out {out!r}: its stale lock {str(lock)!r} cannot be removed: {error}"
            ) from None
    else:
        raise AvgloveError(f"--out {out!r}: its lock {str(lock)!r} could not be taken")
    try:
        yield
    finally:
        holder = _lock_holder(lock)
        if holder is not None and holder.get("pid") == mine["pid"] and holder.get("host") == mine["host"]:
            try:
                os.unlink(lock)
            except OSError:
                pass


def _take_lock(lock: Path, mine: dict[str, Any]) -> bool:
    """Create ``lock`` holding ``mine``, whole: written beside it, then linked into place (never empty while it
    exists); False where another lock is there. Where links are not supported, created exclusively, then
    written."""
    temporary = lock.with_name(f"{lock.name}.{os.getpid()}.{secrets.token_hex(4)}")
    try:
        temporary.write_text(json.dumps(mine))
        try:
            os.link(temporary, lock)
        except FileExistsError:
            return False
        except OSError as error:
            if error.errno not in (errno.EPERM, errno.ENOTSUP, errno.EXDEV, errno.EMLINK):
                raise
            try:
                fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                return False
            with os.fdopen(fd, "w") as handle:
                json.dump(mine, handle)
        return True
    finally:
        try:
            temporary.unlink()
        except OSError:
            pass


_START_SLACK_S = 2.0
"""How much later than a lock says its run started the process of its pid may have started (clock ticks, the
boot time's rounding), and still be that run."""


def _since(holder: dict[str, Any]) -> str:
    """When the holder says it started, or ``?`` where that is no time."""
    started = holder.get("started")
    if isinstance(started, bool) or not isinstance(started, (int, float)):
        return "?"
    try:
        return time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(started))
    except (OverflowError, OSError, ValueError):
        return "?"


def _process_started(pid: int) -> float | None:
    """When process ``pid`` started (seconds since the epoch), where the system says (Linux /proc); else None."""
    try:
        stat_line = Path(f"/proc/{pid}/stat").read_text()
        boot = next(
            float(line.split()[1])
            for line in Path("/proc/stat").read_text().splitlines()
            if line.startswith("btime")
        )
        ticks = float(stat_line.rsplit(")", 1)[1].split()[19])
        return boot + ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, StopIteration):
        return None


def _lock_holder(lock: Path) -> dict[str, Any] | None:
    try:
        holder = json.loads(lock.read_text())
    except (OSError, ValueError):
        return None
    return holder if isinstance(holder, dict) else None


def _alive(holder: dict[str, Any], host: str) -> bool:
    """Whether the process that holds a lock still runs: assumed for another host (it cannot be judged here);
    on this one, its pid must name a process that started no later than the lock says the run did (a pid
    reused by a newer process, as in a new container, is not the run)."""
    pid = holder.get("pid")
    if holder.get("host") != host:
        return True
    if isinstance(pid, bool) or not isinstance(pid, int) or not 0 < pid < 2**31:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: it exists
        pass
    except (OverflowError, OSError):
        return False
    started, began = holder.get("started"), _process_started(pid)
    if began is not None and isinstance(started, (int, float)) and not isinstance(started, bool):
        return began <= started + _START_SLACK_S
    return True
    return True
