"""The sweep cache: one JSON file per point, checked on every read, healed where it is bad.

An entry is ``{"format": 1, "sha256": ..., "row": {...}}``, the row a sweep record's flat form
(compare/records.py: the cache is one of the two places a record is a dict), the digest over its
canonical JSON, written atomically (compare.files.atomic_write).  On read, an entry that does not
parse, whose digest does not match, or whose row breaks the row schema (``check_row``) is reported
as a CacheWarning naming its path, moved aside to ``<key>.bad`` and treated as absent, so the
sweep computes that point again and goes on.  So is anything at an entry's name that is not a
regular file of at most MAX_ENTRY bytes (a FIFO, a device, a socket, a symlink, a folder, a huge
file): it is never opened for reading, or opened without blocking and dropped unread.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import stat
import warnings
from dataclasses import dataclass
from pathlib import Path

from ..case import Case
from ..result import Failure, Status
from .files import atomic_write, check_folder
from .records import EngineId, SweepRecord

FORMAT = 1

MAX_ENTRY = 4 * 2**20
"""Bytes an entry may have: a row is 1-2 KB (f4 1.0 KB, ritz 1.5 KB, exudyn 1.9 KB, measured),
so 4 MiB allows 2000 times that for an engine's extra fields while a huge file is not read."""

_KINDS = {stat.S_IFIFO: "a FIFO", stat.S_IFCHR: "a character device", stat.S_IFBLK: "a block device",
          stat.S_IFSOCK: "a socket", stat.S_IFLNK: "a symbolic link", stat.S_IFDIR: "a folder"}


class CacheWarning(UserWarning):
    """A cache entry was bad: reported, moved aside and recomputed."""


def _digest(row: dict) -> str:
    return hashlib.sha256(json.dumps(row, sort_keys=True).encode()).hexdigest()


def check_row(row, engine_key: str, case: Case) -> None:
    """ValueError unless ``row`` is a sweep row of this engine and case with a known status, which
    makes a SweepRecord."""
    if not isinstance(row, dict):
        raise ValueError(f"the row is {type(row).__name__}, not an object")
    if row.get("engine_key") != engine_key:
        raise ValueError("the row belongs to another engine")
    try:
        same = Case.from_dict(row) == case
    except (KeyError, TypeError, ValueError):
        same = False
    if not same:
        raise ValueError("the row belongs to another case")
    statuses = {s.value for s in Status}
    if row.get("status") not in statuses:
        raise ValueError(f"unknown status {row.get('status')!r} (known: {', '.join(sorted(statuses))})")
    if not isinstance(row.get("reason"), str) or not isinstance(row.get("model"), str):
        raise ValueError("model and reason must be strings")
    failure = row.get("failure")
    if failure is not None:
        if failure not in {f.value for f in Failure} or row["status"] != Status.FAILED.value:
            raise ValueError(f"failure {failure!r} is no failure of a failed row")
        if Failure(failure).transient:
            raise ValueError(f"a transient failure ({failure}) is never cached")
    if row["status"] == Status.LOCKED.value:
        tau_D = row.get("tau_D")
        if isinstance(tau_D, bool) or not isinstance(tau_D, (int, float)) or not math.isfinite(tau_D):
            raise ValueError(f"a locked row needs a finite tau_D, got {tau_D!r}")
    return SweepRecord.from_row(row, EngineId(row["model"], engine_key, row.get("engine_version")))


class _NotAnEntry(Exception):
    """What is at an entry's name is no regular file of at most MAX_ENTRY bytes."""


def _why_not(st: os.stat_result) -> str | None:
    """Why a file of this status is no entry, or None when it may be one."""
    if not stat.S_ISREG(st.st_mode):
        return f"{_KINDS.get(stat.S_IFMT(st.st_mode), 'a special file')}, not a regular file"
    if st.st_size > MAX_ENTRY:
        return f"{st.st_size} bytes, more than the {MAX_ENTRY} an entry may have"
    return None


def _read_entry(path: Path) -> str:
    """The text of a regular file of at most MAX_ENTRY bytes, else _NotAnEntry.  lstat first, so
    that a device or FIFO is never opened; O_NONBLOCK and O_NOFOLLOW so that one put there after
    it neither blocks nor is followed (an OSError), fstat to check what was opened, and at most
    MAX_ENTRY + 1 bytes read (it may grow after fstat)."""
    why = _why_not(os.lstat(path))
    if why is None:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0))
        with os.fdopen(fd, "rb") as f:
            why = _why_not(os.fstat(fd))
            if why is None:
                data = f.read(MAX_ENTRY + 1)
                if len(data) <= MAX_ENTRY:
                    return data.decode()
                why = f"more than the {MAX_ENTRY} bytes an entry may have"
    raise _NotAnEntry(why)


@dataclass(frozen=True)
class Cache:
    """A cache folder (made and checked writable by ``open``)."""

    folder: Path

    @classmethod
    def open(cls, folder, name: str = "cache_dir") -> "Cache":
        return cls(check_folder(name, folder))

    def path(self, key: str) -> Path:
        return self.folder / f"{key}.json"

    def store(self, key: str, record: SweepRecord) -> None:
        """Write one record as its row, unless its failure is transient (it may not recur: not cached)."""
        if record.failure is not None and record.failure.transient:
            return
        row = record.row()
        atomic_write(self.path(key), json.dumps({"format": FORMAT, "sha256": _digest(row), "row": row}))

    def load(self, key: str, engine_key: str, case: Case) -> dict | None:
        """The row of ``key``, or None when absent or bad (a bad entry is reported and moved aside)."""
        read = self._read(key, engine_key, case)
        return None if read is None else read[0]

    def record(self, key: str, engine: EngineId, case: Case) -> SweepRecord | None:
        """The record of ``key`` made by ``engine`` on ``case``, or None (``load``)."""
        read = self._read(key, engine.key, case)
        return None if read is None else dataclasses.replace(read[1], engine=engine)

    def _read(self, key: str, engine_key: str, case: Case) -> tuple[dict, SweepRecord] | None:
        """The row of ``key`` and the record that checking it made, or None (absent, or bad: healed)."""
        path = self.path(key)
        try:
            text = _read_entry(path)
        except FileNotFoundError:
            return None
        except _NotAnEntry as err:
            return self._heal(path, str(err))
        except (OSError, UnicodeDecodeError) as err:
            return self._heal(path, f"unreadable ({err})")
        try:
            entry = json.loads(text)
        except ValueError as err:
            return self._heal(path, f"not JSON ({err})")
        if not isinstance(entry, dict) or entry.get("format") != FORMAT or "row" not in entry:
            return self._heal(path, f"not a format-{FORMAT} cache entry")
        row = entry["row"]
        if entry.get("sha256") != _digest(row):
            return self._heal(path, "its checksum does not match its content")
        try:
            return row, check_row(row, engine_key, case)
        except ValueError as err:
            return self._heal(path, str(err))

    def _heal(self, path: Path, why: str) -> None:
        bad = path.with_suffix(".bad")
        try:
            _move_aside(path, bad)
        except FileNotFoundError:      # a concurrent sweep on this cache moved it first
            pass
        except OSError as err:
            warnings.warn(f"bad cache entry {path}: {why}; it could not be moved aside ({err.strerror}): "
                          "computed again", CacheWarning, stacklevel=3)
            return None
        warnings.warn(f"bad cache entry {path}: {why}; moved to {bad.name} and computed again", CacheWarning,
                      stacklevel=3)
        return None


def _move_aside(path: Path, bad: Path) -> None:
    """Rename path to bad (a rename opens neither, so a FIFO does not block).  An earlier bad entry
    of another kind in the way (a file where this is a folder, or the reverse) is removed first:
    the newer one is kept; a folder only when empty."""
    try:
        os.replace(path, bad)
    except FileNotFoundError:
        raise
    except OSError:
        if not os.path.lexists(bad):
            raise
        (os.rmdir if bad.is_dir() and not bad.is_symlink() else os.unlink)(bad)
        os.replace(path, bad)
