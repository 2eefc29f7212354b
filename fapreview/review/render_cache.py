"""A cache of rendered PNGs per sample (``migrations/0007``), so that reopening a queue does not
render every face again; a cache, not a record, so rows are replaced or dropped freely.

A row is keyed by a digest of what its picture is a render of: the sample's FAP values as stored,
the view, the pixel size, the head and the render's options. Reading recomputes the digest from
the sample as it is stored now and takes only a row of that digest, so a picture is never shown
for anything but what it shows. On a server a reviewer's renders are their own (``owner``: their
role) and only a lead writes those everyone reads (``owner`` ''), so that no reviewer chooses the
faces another judges; a file has one cache, as it has one reader's rights.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from typing import Any, NamedTuple

from ..core.datafile import dumps
from ..core.errors import UnknownTargetError
from ..core.review_terms import MAX_ID, Target, TargetLike, check_id
from .db import utc_now
from .engine.base import Rights, Tx
from .errors import StoreError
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


class RenderKey(NamedTuple):
    """What, besides the sample, a render shows: the view, the (width, height) in pixels, the head
    (its model name and digest) and any options of the render (JSON values)."""

    view: str
    size: tuple[int, int]
    head: str
    options: Mapping[str, Any]


def owner(rights: Rights) -> str:
    """Whose renders a connection writes and reads first: a reviewer's role its own, a lead, the
    owner, a superuser and a file the shared ones ('')."""
    return "" if rights.role is None or rights.reads_all else rights.role


def digest(values: str, key: RenderKey) -> str:
    """SHA-256 of what a render shows: the sample's stored values (their JSON text) and the key."""
    width, height = _size(key.size)
    text = dumps({"values": values, "view": key.view, "size": [width, height], "head": key.head,
                  "options": dict(key.options)}, None)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _values(tx: Tx, sample: int) -> str:
    return str(tx.execute("SELECT fap_values FROM samples WHERE id = ?", (sample,)).fetchone()[0])


def store(tx: Tx, sample: int, key: RenderKey, owner: str, png: bytes) -> None:
    width, height = _size(key.size)
    tx.execute(
        "INSERT INTO renders (sample_id, digest, owner, view, width, height, head, png, created)"
        " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (digest, owner)"
        " DO UPDATE SET png = excluded.png, created = excluded.created",
        (sample, digest(_values(tx, sample), key), owner, key.view, width, height, key.head,
         bytes(png), utc_now()),
    )


def load(tx: Tx, sample: int, key: RenderKey, owner: str) -> bytes | None:
    """The PNG of ``sample`` under ``key`` that ``owner`` wrote, else a shared one, else None."""
    rows = tx.rows("SELECT owner, png FROM renders WHERE sample_id = ? AND digest = ?"
                   " AND owner IN (?, '')", (sample, digest(_values(tx, sample), key), owner))
    found = sorted(rows, key=lambda r: r[0] != owner)  # the reader's own first
    return bytes(found[0][1]) if found else None


def _size(size: tuple[int, int]) -> tuple[int, int]:
    """A render's (width, height) in pixels, as the table can hold them."""
    width, height = (int(v) for v in size)
    if not (0 < width <= MAX_ID and 0 < height <= MAX_ID):
        raise StoreError(f"a render size is whole numbers of pixels from 1 to {MAX_ID}, not "
                         f"{width} x {height}")
    return width, height


def clear(tx: Tx) -> int:
    return int(tx.execute("DELETE FROM renders").rowcount)
