"""Writing an export into a folder that already exists and is empty, in place.

``export -o DIR`` promises "a new or empty folder". A new folder is made whole beside its name and
renamed into place; an existing empty one cannot always be renamed: a mount point cannot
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

import os
import re
import secrets
from collections.abc import Mapping
from pathlib import Path

#: The hidden name of a file being written (``.profiles.json.part-1a2b3c4d``).
PART = re.compile(r"^\.[A-Za-z0-9_.+-]+\.part-[0-9a-f]{8}$")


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
