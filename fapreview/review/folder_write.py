"""A folder written whole or not at all: the export's and the study report's.

``export -o DIR`` promises "a new or empty folder". A new folder is made whole beside its name and
renamed into place (:func:`write_folder`); an existing empty one cannot always be renamed: a mount point cannot
("Device or resource busy"), nor a folder whose parent fapreview may not write. So an empty
folder is filled where it is, still never with half an export:

1. every file is written and flushed under a hidden name inside the folder
   (``.NAME.part-TOKEN``): a full disk or a crash here leaves only hidden files, which are
   removed (a crash's leftovers are removed by the next export into the folder);
2. only then is each renamed to its name, ``profiles.json`` (the marker of a whole export) last;
   a rename within one folder does not fail for want of space, and should one fail anyway, what
   was renamed is removed again, so the folder is empty as before.
"""

from __future__ import annotations

import errno
import os
import re
import secrets
import shutil
from collections.abc import Mapping
from pathlib import Path

from ..core.paths import output_problem
from .errors import ExportError

#: Errors that mean the disk is full.
_NO_SPACE = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG}
#: Why a folder cannot be renamed where it is (a mount point, a read-only parent).
_NOT_HERE = {errno.EBUSY, errno.EACCES, errno.EPERM, errno.EROFS, errno.EXDEV}
#: The hidden name of a file being written (``.profiles.json.part-1a2b3c4d``).
PART = re.compile(r"^\.[A-Za-z0-9_.+-]+\.part-[0-9a-f]{8}$")


def check_folder(out: Path) -> None:
    """Refuse a destination folder that names no folder to be (a symbolic link loop, a path
    through a file, a named pipe), saying what it is, before anything is written."""
    problem = output_problem(out, "folder")
    if problem is not None:
        raise ExportError(f"{out} {problem}; choose another -o")


def write_file(path: Path, data: bytes) -> None:
    """A new file with ``data``, flushed to the disk before this returns."""
    with open(path, "xb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())


def fsync_dir(path: Path) -> None:
    """Make a folder's renames durable."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def leftovers(folder: Path) -> list[Path]:
    """Hidden part files an interrupted export left in ``folder``."""
    return [p for p in folder.iterdir() if p.is_file() and PART.match(p.name)]


def write_in_place(folder: Path, files: Mapping[str, bytes], last: str) -> None:
    """Fill the empty ``folder`` with ``files`` (name -> bytes), ``last`` renamed last; all of
    them or, raising the ``OSError``, none."""
    for stale in leftovers(folder):
        stale.unlink()
    token = secrets.token_hex(4)
    order = sorted(files, key=lambda name: (name == last, name))
    hidden = {name: folder / f".{name}.part-{token}" for name in order}
    placed: list[Path] = []
    try:
        for name in order:
            write_file(hidden[name], files[name])
        fsync_dir(folder)
        for name in order:
            os.rename(hidden[name], folder / name)
            placed.append(folder / name)
        fsync_dir(folder)
    except BaseException:
        for path in [*hidden.values(), *placed]:
            path.unlink(missing_ok=True)
        raise


def write_folder(out: Path, files: Mapping[str, bytes]) -> None:
    """Write ``files`` as the folder ``out``, whole or not at all (a hidden sibling renamed into
    place); the study report writes its folder the same way."""
    parent = out.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise write_failure(out, err) from None
    tmp = parent / f".{out.name}.export-{os.getpid()}-{secrets.token_hex(4)}"
    old: Path | None = None
    try:
        os.mkdir(tmp)
        for name in sorted(files):
            if "/" in name:  # a bundle's folders (stimuli/, jspsych/)
                (tmp / name).parent.mkdir(parents=True, exist_ok=True)
            write_file(tmp / name, files[name])
        fsync_dir(tmp)
        if out.exists():
            old = parent / f".{out.name}.old-{os.getpid()}-{secrets.token_hex(4)}"
            os.rename(out, old)
        try:
            os.rename(tmp, out)
        except OSError:
            if old is not None:
                os.rename(old, out)
                old = None
            raise
        fsync_dir(parent)
    except OSError as err:
        shutil.rmtree(tmp, ignore_errors=True)
        raise write_failure(out, err) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def write_failure(out: Path, err: OSError) -> ExportError:
    """What to say when writing ``out`` failed: no space, a folder that cannot be replaced
    whole, or the system's reason; nothing was written either way."""
    if err.errno in _NO_SPACE:
        return ExportError(
            f"export to {out} failed: no space left for it ({err.strerror}); "
            "nothing was written, free some space and export again"
        )
    name = Path(err.filename) if err.filename else None
    if name is not None and name.name.startswith("."):  # one of ours, hidden: name its folder
        name = name.parent
    where = f" ({name})" if name is not None else ""
    if err.errno in _NOT_HERE and out.is_dir():
        return ExportError(f"export to {out} failed: {err.strerror or err}{where}: the earlier "
                           "export there cannot be replaced as a whole (a mount point, or a "
                           "folder in a read-only one); empty the folder and export again (an "
                           "empty folder is filled in place); nothing was written")
    return ExportError(f"export to {out} failed: {err.strerror or err}{where}; nothing was written")
