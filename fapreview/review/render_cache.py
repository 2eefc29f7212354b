"""A cache of rendered PNGs per sample (``migrations/0002``), so that reopening a queue does not
render every face again. Keyed by what changes the picture: the sample, the view, the pixel size
and the head; a cache, not a record, so rows are replaced or dropped freely."""

from __future__ import annotations

from .db import utc_now
from .engine.base import Tx
from .errors import StoreError, UnknownTargetError
from .records import MAX_ID, Target, TargetLike, check_id
from .verdicts import resolve

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def sample_id(tx: Tx, sample: TargetLike) -> int:
    """The row id of a sample named by its row id (an int) or as a target (``12/1``, its first
    sample, or ``(12, 0)``)."""
    if isinstance(sample, int) and not isinstance(sample, bool):
        check_id(sample, "sample with id")
        if tx.execute("SELECT 1 FROM samples WHERE id = ?", (sample,)).fetchone() is None:
            raise UnknownTargetError(f"there is no sample with id {sample} in {tx.location}")
        return sample
    target = Target.parse(sample)
    if not target.is_sample:
        raise UnknownTargetError(f"{target} is a candidate; renders belong to samples such as "
                                 f"{Target(target.candidate_id, 0)}")
    found = resolve(tx, target)
    assert found is not None
    return found


def check_png(png: bytes) -> None:
    """The cache holds PNG images only."""
    if not png.startswith(PNG_MAGIC):
        raise StoreError("the render cache holds PNG images only")


def store(tx: Tx, sample: int, view: str, size: tuple[int, int], head: str,
          png: bytes) -> None:
    width, height = _size(size)
    tx.execute(
        "INSERT INTO renders (sample_id, view, width, height, head, png, created)"
        " VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT (sample_id, view, width, height, head)"
        " DO UPDATE SET png = excluded.png, created = excluded.created",
        (sample, view, width, height, head, bytes(png), utc_now()),
    )


def load(tx: Tx, sample: int, view: str, size: tuple[int, int],
         head: str) -> bytes | None:
    width, height = _size(size)
    row = tx.execute(
        "SELECT png FROM renders WHERE sample_id = ? AND view = ? AND width = ?"
        " AND height = ? AND head = ?",
        (sample, view, width, height, head),
    ).fetchone()
    return None if row is None else bytes(row[0])


def _size(size: tuple[int, int]) -> tuple[int, int]:
    """A render's (width, height) in pixels, as the table can hold them."""
    width, height = (int(v) for v in size)
    if not (0 < width <= MAX_ID and 0 < height <= MAX_ID):
        raise StoreError(f"a render size is whole numbers of pixels from 1 to {MAX_ID}, not "
                         f"{width} x {height}")
    return width, height


def clear(tx: Tx) -> int:
    return int(tx.execute("DELETE FROM renders").rowcount)
