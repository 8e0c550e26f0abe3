"""Writing files: an output is either replaced whole or left alone.

A top-level helper beside :mod:`vhdsl.source` (which reads files) so that every stage
and command may use it: it imports only the standard library.

:func:`write_atomic` decides by what the output path is:

* a **regular file, or nothing yet**: the data goes to a temporary file in the
  target's own folder (so the final rename never crosses a file system), is flushed
  and fsynced, gets the old file's permission bits (or, for a new file, the bits the
  umask allows), and is then ``os.replace``-d over the target — atomic on POSIX and
  Windows. The temporary name is short and fixed in length (``.vhc-XXXXXXXX.tmp``),
  so any legal file name can be written;
* a **symbolic link**: the link is followed to its final target, which is replaced as
  above; the link itself stays a link;
* anything else that exists — a **character device** (``/dev/null``, ``/dev/stdout``),
  a **FIFO**, a socket — is opened and written in place, since replacing it by a
  regular file would destroy it;
* ``-`` means standard output (see :func:`write_output`).

Refused with :class:`OutputRefused` (an ``OSError``, so callers report it like any
write failure): a folder, an existing file or a folder without any write permission
bit (refused even for root, who could write it — a read-only mark is a request),
and a path that is one of the ``inputs`` given.

On any error the temporary file is removed and the error propagates: a reader never
sees a half-written file, and an existing one stays byte-identical.
"""

from __future__ import annotations

import errno
import os
import stat
import sys
import tempfile
from pathlib import Path


class OutputRefused(OSError):
    """An output vhc will not write (``strerror`` says why, in words)."""

    def __init__(self, why: str):
        super().__init__(errno.EPERM, why)


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.realpath(a) == os.path.realpath(b)


def write_output(path: str | os.PathLike, data: bytes, *, inputs=()) -> None:
    """Write ``data`` to ``path``: standard output for ``-``, else :func:`write_atomic`."""
    if str(path) == "-":
        out = getattr(sys.stdout, "buffer", None)
        if out is None:  # a text stream put in place of sys.stdout (tests, embedding)
            sys.stdout.write(data.decode("utf-8"))
        else:
            sys.stdout.flush()
            out.write(data)
            out.flush()
        return
    write_atomic(path, data, inputs=inputs)


def write_atomic(path: str | os.PathLike, data: bytes, *, inputs=()) -> None:
    """Write ``data`` to ``path`` as the module docstring says; ``inputs`` are the
    files the data was made from, which are never overwritten."""
    for source in inputs:
        if os.path.exists(path) and _same_file(str(path), str(source)):
            raise OutputRefused(f"it is the input file `{source}`; choose another output name")
    try:
        info = os.stat(path)  # follows links: what the path finally is
    except FileNotFoundError:
        info = None
    if info is not None and stat.S_ISDIR(info.st_mode):
        raise OutputRefused("it is a folder")
    if info is not None and not stat.S_ISREG(info.st_mode):
        # A device, FIFO or socket (`/dev/stdout` is a link to one): write in place,
        # through the path as given (O_TRUNC is harmless on devices and pipes).
        with open(path, "wb") as out:
            out.write(data)
        return
    # A link to a regular file (or to a name not yet there): replace its final target.
    target = Path(os.path.realpath(path)) if os.path.islink(path) else Path(path)
    if info is not None and not info.st_mode & 0o222:
        raise OutputRefused("the file is read-only")
    folder = target.parent if str(target.parent) else Path(".")
    try:
        folder_mode = os.stat(folder).st_mode
    except FileNotFoundError:
        raise OutputRefused(f"the folder `{folder}` does not exist") from None
    if not folder_mode & 0o222:
        raise OutputRefused(f"the folder `{folder}` is read-only")
    fd, temp = tempfile.mkstemp(prefix=".vhc-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(data)
            out.flush()
            os.fsync(out.fileno())
        if info is not None:
            mode = stat.S_IMODE(info.st_mode)
        else:
            # os.umask is the only way to read the umask: set it and put it back.
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.chmod(temp, mode)
        os.replace(temp, target)
    except BaseException:
        # Any failure to remove the temporary must not hide the error that got us here.
        try:
            os.unlink(temp)
        except OSError:
            pass
        raise


__all__ = ["OutputRefused", "write_atomic", "write_output"]
