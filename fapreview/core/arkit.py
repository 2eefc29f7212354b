"""ARKit's 52 blendshape weights from FAP values, and the Live Link Face CSV that carries them.

The mapping is a table (``data/arkit_blendshapes.json``), one row per ARKit shape with its source:
a shape that describes an action unit (mouthSmileLeft: the lip corner puller on the face's left)
takes that action unit's intensity on that side from the FACS fit (:mod:`.facs`), Greta's full
intensity being weight 1; a shape that describes one FAP's movement (jawOpen, the eyes' gaze,
tongueOut) is that FAP's value over the value at which a published source (Greta's library, the FAP
table) puts the movement's extreme, clipped to 0..1; a shape no FAP or action unit can express
(mouthClose, mouthRoll*, noseSneer* ...) is 0, and the row says why. Every correspondence is
fapreview's reading of Apple's descriptions and of the FAP and FACS definitions: no published
FAP -> ARKit table was found.

The Live Link Face CSV has the columns the app records, in its order: ``Timecode``,
``BlendShapeCount`` (61), the 52 shapes, then the head's and eyes' yaw, pitch and roll, each
angle in degrees over 180 as Epic's ARKit conversion writes them. Its timecode is
``HH:MM:SS:FF.fff`` in frames of 1/30 s with their fraction, the form Epic's importer reads (it takes
frame numbers up to 30 as a 30 fps recording), so a take at any frame rate keeps its timing.
"""

from __future__ import annotations

import csv
import functools
import io
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from typing import Any

from .errors import FapreviewError
from .facs import AuFit, fit_action_units
from .faps import ANGLE_UNIT, FAPS
from .values import FapValues, as_dict

#: The frame rate of the Live Link Face timecode's frame field (see the module's docstring).
TIMECODE_FPS = 30


@dataclass(frozen=True)
class Shape:
    """One ARKit blendshape and how fapreview computes it."""

    name: str  # Apple's identifier, e.g. "mouthSmileLeft"
    apple: str  # what Apple says it describes, in fapreview's words
    au: str | None
    side: str | None
    fap: int | None
    sign: int
    full: float
    source: str
    cannot: str  # what the row cannot express ("" when nothing is left out)
    url: str

    @property
    def column(self) -> str:
        """The Live Link Face CSV's name of the shape (``MouthSmileLeft``)."""
        return self.name[0].upper() + self.name[1:]


@dataclass(frozen=True)
class Rotation:
    """A Live Link Face rotation column and the FAP it comes from (None: always 0)."""

    column: str
    fap: int | None
    sign: int
    source: str
    sign_source: str


@dataclass(frozen=True)
class ArkitMap:
    shapes: tuple[Shape, ...]
    rotations: tuple[Rotation, ...]
    sources: Mapping[str, str]
    note: str

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.shapes)

    @property
    def columns(self) -> tuple[str, ...]:
        """The Live Link Face CSV's header."""
        return ("Timecode", "BlendShapeCount", *(s.column for s in self.shapes),
                *(r.column for r in self.rotations))


@functools.lru_cache(maxsize=1)
def arkit_map() -> ArkitMap:
    """The packaged table, checked: the 52 shapes once each, every action unit in Greta's library,
    every FAP a FAP."""
    from .authoring import au_table

    raw = json.loads(resources.files("fapreview.core").joinpath("data/arkit_blendshapes.json").read_text("utf-8"))
    shapes = []
    for row in raw["shapes"]:
        src: Mapping[str, Any] = row["from"] or {}
        shapes.append(Shape(row["shape"], row["apple"], src.get("au"), src.get("side"), src.get("fap"),
                            int(src.get("sign", 0)), float(src.get("full", 0)), row["source"], row["cannot"],
                            row["url"]))
    rotations = tuple(Rotation(r["column"], r["fap"], int(r["sign"]), r["source"], r["sign_source"])
                      for r in raw["rotations"])
    names = [s.name for s in shapes]
    aus = au_table()
    if len(names) != 52 or len(set(names)) != 52:
        raise FapreviewError("the packaged ARKit table does not hold the 52 shapes once each")
    for s in shapes:
        if (s.au is not None and s.au not in aus) or (s.fap is not None and (s.fap not in FAPS or s.full <= 0)):
            raise FapreviewError(f"the packaged ARKit table's row {s.name} names no usable source")
    return ArkitMap(tuple(shapes), rotations, dict(raw["sources"]), raw["note"])


def arkit_weights(values: FapValues, fit: AuFit | None = None) -> dict[str, float]:
    """The 52 weights (0..1, Apple's order) of an expression; ``fit`` is its FACS fit, if made."""
    vals = as_dict(values)
    fit = fit if fit is not None else fit_action_units(vals)
    out: dict[str, float] = {}
    for s in arkit_map().shapes:
        if s.au is not None:
            w = fit.side(s.au, s.side)
        elif s.fap is not None:
            w = s.sign * vals.get(s.fap, 0) / s.full
        else:
            w = 0.0
        out[s.name] = round(min(max(w, 0.0), 1.0), 6)
    return out


def rotation_columns(values: FapValues) -> dict[str, float]:
    """The head's and eyes' yaw, pitch and roll of the Live Link Face CSV (degrees / 180)."""
    vals = as_dict(values)
    out = {}
    for r in arkit_map().rotations:
        angle = 0.0 if r.fap is None else r.sign * vals.get(r.fap, 0) * ANGLE_UNIT
        out[r.column] = round(math.degrees(angle) / 180.0, 8)
    return out


def timecode(frame: int, fps: int) -> str:
    """``HH:MM:SS:FF.fff`` of a frame at ``fps``, in 1/30 s frames and thousandths of one."""
    thousandths = (frame * TIMECODE_FPS * 1000 * 2 + fps) // (2 * fps)  # rounded half up
    frames, fraction = divmod(thousandths, 1000)
    seconds, ff = divmod(frames, TIMECODE_FPS)
    minutes, ss = divmod(seconds, 60)
    hh, mm = divmod(minutes, 60)
    return f"{hh:02d}:{mm:02d}:{ss:02d}:{ff:02d}.{fraction:03d}"


def livelink_csv(rows: Sequence[tuple[Mapping[str, float], Mapping[str, float]]], fps: int) -> str:
    """A Live Link Face CSV of frames, each its 52 weights and its rotation columns, at ``fps``."""
    table = arkit_map()
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(table.columns)
    count = len(table.shapes) + len(table.rotations)
    for k, (weights, rotations) in enumerate(rows):
        writer.writerow([timecode(k, fps), count, *(f"{weights[s.name]:.6f}" for s in table.shapes),
                         *(f"{rotations[r.column]:.6f}" for r in table.rotations)])
    return buf.getvalue()
