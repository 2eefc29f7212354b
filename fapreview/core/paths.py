"""What a path names, asked before anything opens it: one helper for every file argument.

A lexicon, a library, a `.fap` file, a review database, a backup's source: each must be a
regular file. A named pipe given in its place makes ``open()`` wait for a writer for ever, a
device such as ``/dev/zero`` reads as an endless stream or as nothing at all, a symbolic link
loop fails with a message about something else ("Not a directory"). So every such argument is
looked at with ``stat`` (which never blocks) and refused with what it is; a file that is read is
then opened without blocking and looked at again through its descriptor, so that nothing
swapped in between can hang the reader either.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path
from typing import BinaryIO, Literal

Want = Literal["file", "folder"]

_NOT_A_FILE = {
    stat.S_IFIFO: "is a named pipe (FIFO), not a regular file (opening it would wait for "
                  "another program to write to it)",
    stat.S_IFCHR: "is a device, not a regular file (it would read as an endless stream, or as "
                  "nothing)",
    stat.S_IFBLK: "is a block device, not a regular file",
    stat.S_IFSOCK: "is a socket, not a regular file",
}


def path_problem(path: str | os.PathLike[str], want: Want = "file",
                 missing_ok: bool = False) -> str | None:
    """What is wrong with ``path`` as a regular file (``want="folder"``: as a folder), as the
    end of a sentence that starts with the path ("is a named pipe (FIFO), not a regular file"),
    or None when it is one (or, with ``missing_ok``, when nothing is there yet). Never opens
    it, so a named pipe cannot block."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        if os.path.islink(path):
            return f"is a symbolic link to {os.readlink(path)}, which does not exist"
        return None if missing_ok else "does not exist"
    except OSError as err:
        return _stat_failure(err)
    if want == "folder":
        return None if stat.S_ISDIR(mode) else "exists and is not a folder"
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "is a folder, not a file"
    return _NOT_A_FILE.get(stat.S_IFMT(mode), "is not a regular file")


def _stat_failure(err: OSError) -> str:
    if err.errno == errno.ELOOP:
        return ("is a symbolic link loop (its links lead back to themselves), so it names "
                "nothing")
    if err.errno == errno.ENOTDIR:
        return "cannot be reached: a part of its path is a file, not a folder"
    if err.errno == errno.EACCES:
        return "cannot be reached (permission denied on a folder of its path)"
    if err.errno == errno.ENAMETOOLONG:
        return "is too long a name for this system"
    return f"cannot be looked at ({err.strerror or err})"


def open_regular(path: str | os.PathLike[str]) -> BinaryIO:
    """``path`` opened for reading once it is known to be a regular file: opened without
    blocking (a named pipe put there meanwhile cannot hang it) and checked again through the
    descriptor. Raises :class:`OSError` for what the system refuses, and
    :class:`NotRegularError` (an ``OSError`` too) saying what else the path is."""
    problem = path_problem(path)
    if problem is not None:
        raise NotRegularError(problem, path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0) \
        | getattr(os, "O_CLOEXEC", 0)
    fd = os.open(path, flags)
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise NotRegularError(_NOT_A_FILE.get(stat.S_IFMT(mode), "is not a regular file"),
                                  path)
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


class NotRegularError(OSError):
    """A path that names something other than a regular file; ``problem`` says what."""

    def __init__(self, problem: str, path: str | os.PathLike[str]) -> None:
        super().__init__(errno.EINVAL, problem, str(path))
        self.problem = problem

    def __str__(self) -> str:
        return f"{self.filename} {self.problem}"


def output_problem(path: str | os.PathLike[str], want: Want = "file") -> str | None:
    """What is wrong with ``path`` as a place to write a new file (or folder): None when
    nothing is there or a regular file (a folder) is; else what is there, or why the path
    cannot be reached (a symbolic link loop, a file where a folder should be)."""
    problem = path_problem(path, want, missing_ok=True)
    if problem is not None:
        return problem
    parent = Path(path).parent
    if not os.path.lexists(path) and str(parent) not in ("", "."):
        above = path_problem(parent, "folder", missing_ok=True)
        if above is not None:
            return f"cannot be made: {parent} {above}"
    return None
