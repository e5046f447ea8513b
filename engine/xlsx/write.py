"""The file writer: a run's cell patch applied to the workbook on disk, and nothing else.

:func:`write_patch` patches the bytes that were read (:mod:`engine.xlsx.package`: only the
patched ``<c>`` elements change, every other zip part is copied byte for byte), then replaces
the file atomically:

* the new package goes to a temporary file beside the real file, named
  ``.tripfuel-tmp-<pid>-<random>.xlsx`` (only this tool makes such names), with the mode, owner
  and group of the file it replaces, written and fsync'ed;
* under an exclusive ``flock`` of the file, the writer checks that the file still holds the
  bytes that were read (size, mtime, inode and content).  If another program (or another
  tripfuel) saved it meanwhile, nothing is written and the error says "changed since it was
  read" (exit 2);
* then the temporary file is renamed over the real file, and the folder fsync'ed.

A symlink is written through: its target is replaced in its own folder, and the link stays.
A file with more than one hard link is refused (a rename would split the link, and writing in
place is not atomic); the message says how to proceed.  Every failure is an InputError whose
message ends "the file was not changed"; a kill at any moment leaves the old file or the new one.
"""
from __future__ import annotations

import fcntl
import os
import re
import secrets
from pathlib import Path

from engine import layout
from engine.xlsx.package import PackageError, apply
from macros.errors import InputError

TEMP_PREFIX, TEMP_SUFFIX = ".tripfuel-tmp-", ".xlsx"
_TEMP = re.compile(r"^\.tripfuel-tmp-(\d+)-[0-9a-f]{8,}\.xlsx$")
_UNCHANGED = "the file was not changed"


def temp_name(pid: int | None = None) -> str:
    return f"{TEMP_PREFIX}{os.getpid() if pid is None else pid}-{secrets.token_hex(6)}{TEMP_SUFFIX}"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:   # another user's process
        return True
    return True


def clean_stale_temps(folder: Path) -> list[Path]:
    """Remove temporary files of killed writes in ``folder``: only names this tool makes
    (``.tripfuel-tmp-<pid>-<random>.xlsx``), and only when process <pid> is gone."""
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for e in entries:
        m = _TEMP.match(e.name)
        if not m or int(m.group(1)) == os.getpid() or _alive(int(m.group(1))):
            continue
        try:
            if e.is_file(follow_symlinks=False):
                os.unlink(e.path)
                removed.append(Path(e.path))
        except OSError:
            pass
    return removed


def patched_bytes(book, patch, cached: dict | None = None) -> bytes:
    """The bytes ``book`` was read from, with ``patch`` applied (nothing is written); ``cached``:
    new cached values of formula cells (engine.xlsx.package.apply)."""
    try:
        return apply(book.data, patch, layout.OWNED_STYLES, cached)
    except PackageError as exc:
        raise InputError(f"{book.path}: cannot be written: {exc}; {_UNCHANGED}") from None


def replace_file(target: Path, data: bytes) -> Path:
    """Write ``data`` as the file ``target`` (through a symlink), atomically, without a
    changed-since-read check (``make workbook``, ``-o`` to another file)."""
    return _write(Path(target), data, None)


def write_patch(book, patch, target: Path | None = None, cached: dict | None = None) -> Path:
    """Apply ``patch`` to the workbook ``book`` was read from, writing ``target`` (default: in place).

    ``cached``: (sheet, cell) -> new cached value of a formula cell (the results block), so that
    LibreOffice, which by default shows the cached values of an .xlsx, shows the new ones.
    Returns the real path written (a symlink's target)."""
    source = Path(book.path)
    target = Path(target) if target is not None else source
    real = Path(os.path.realpath(target))
    folder = real.parent
    if not folder.is_dir():
        raise InputError(f"{folder}: no such folder; nothing was written")
    st = _stat(real)
    if st is not None and st.st_nlink > 1:
        raise InputError(f"{target}: the file has {st.st_nlink} hard links; tripfuel replaces a workbook "
                         f"with a rename, which would split them; write the result with -o to another file, or "
                         f"keep one link only (a symlink is written through); {_UNCHANGED}")
    if st is not None and not os.access(real, os.W_OK):
        raise InputError(f"{target}: file is read-only; nothing was written")
    if not os.access(folder, os.W_OK):
        raise InputError(f"{folder}: folder is not writable; nothing was written")
    data = patched_bytes(book, patch, cached)
    in_place = st is not None and os.path.realpath(source) == str(real)
    return _write(target, data, book if in_place else None)


def _write(target: Path, data: bytes, book) -> Path:
    """``data`` into the real file of ``target`` via a temporary file and a rename; with ``book``,
    only if the file still holds what ``book`` read."""
    real = Path(os.path.realpath(target))
    folder = real.parent
    if not folder.is_dir():
        raise InputError(f"{folder}: no such folder; nothing was written")
    st = _stat(real)
    tmp = folder / temp_name()
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except OSError as exc:
        raise InputError(f"{folder}: cannot write into this folder ({exc.strerror or type(exc).__name__}); "
                         f"nothing was written") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            _keep_owner(fh.fileno(), st, target)
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        _replace(tmp, real, book, target)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError):
            raise InputError(f"{target}: cannot be written ({exc.strerror or type(exc).__name__}); "
                             f"{_UNCHANGED}") from None
        raise
    _fsync_dir(folder)
    return real


def _stat(p: Path):
    try:
        return os.stat(p)
    except FileNotFoundError:
        return None


def _keep_owner(fd: int, st, target: Path) -> None:
    """The new file gets the mode, owner and group of the one it replaces (the umask's default for a
    new file)."""
    if st is None:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)
        return
    if (st.st_uid, st.st_gid) != (os.getuid(), os.getgid()):
        try:
            os.fchown(fd, st.st_uid, st.st_gid)
        except PermissionError:
            if st.st_uid != os.getuid():
                raise InputError(f"{target}: belongs to another user (uid {st.st_uid}); replacing it would change "
                                 f"its owner; run tripfuel as that user, or write with -o; {_UNCHANGED}") from None
            raise InputError(f"{target}: has the group gid {st.st_gid}, which you are not in; replacing it would "
                             f"change its group; give it one of your groups (chgrp), or write with -o; "
                             f"{_UNCHANGED}") from None
    os.fchmod(fd, st.st_mode & 0o7777)


def _replace(tmp: Path, real: Path, book, target: Path) -> None:
    """Rename ``tmp`` over ``real``; when writing in place, only if ``real`` still holds what
    ``book`` read (checked under an exclusive flock, which other tripfuel writers also take)."""
    if book is None:
        os.replace(tmp, real)
        return
    try:
        lock_fd = os.open(real, os.O_RDONLY)
    except FileNotFoundError:
        raise InputError(f"{target}: was removed since it was read; {_UNCHANGED}") from None
    try:
        fcntl.flock(lock_fd, fcntl.LOCK_EX)
        if _changed(real, lock_fd, book):
            raise InputError(f"{target}: the file changed since tripfuel read it (another program saved it "
                             f"during the run); run again; {_UNCHANGED}")
        os.replace(tmp, real)
    finally:
        os.close(lock_fd)   # closing releases the lock


def _changed(real: Path, fd: int, book) -> bool:
    now = os.stat(real)
    then = book.stat
    if (now.st_ino, now.st_dev, now.st_size, now.st_mtime_ns) != \
            (then.st_ino, then.st_dev, then.st_size, then.st_mtime_ns):
        return True
    if os.fstat(fd).st_ino != now.st_ino:
        return True
    chunks, left = [], now.st_size
    while left > 0:
        chunk = os.pread(fd, min(left, 1 << 20), now.st_size - left)
        if not chunk:
            break
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks) != book.data


def _fsync_dir(folder: Path) -> None:
    try:
        dfd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:   # a folder that cannot be fsync'ed (some network file systems): the rename stands
        pass
