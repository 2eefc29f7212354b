"""The 68 MPEG-4 Facial Animation Parameters and the FAPU that scale them.

The table is data (``data/faps.csv``, its sources in docs/data.md) so that
every layer reads the same numbers: the rules need to know which FAPs are unidirectional, the face
needs each FAP's feature point, unit and axis, and the `.fap` writer needs the count.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from types import MappingProxyType
from typing import Literal

import numpy as np

from .errors import FapreviewError, brief

N_FAPS = 68
HIGH_LEVEL = (1, 2)
#: FAP value that moves a feature by one whole FAPU0 (the "1024 rule").
FAPU_STEPS = 1024
#: The angle unit of rotation FAPs, in radians.
ANGLE_UNIT = 1e-5

Unit = Literal["IRISD", "ES", "ENS", "MNS", "MW", "AU", "-"]


@dataclass(frozen=True)
class Fap:
    """One FAP as the standard defines it; ``axis`` is the unit vector of a positive value in
    MPEG-4 axes (+x the face's own left, +y up, +z forward), zero for rotations' sense-less rows."""

    num: int
    name: str
    unit: Unit
    unidirectional: bool
    positive: str
    group: int
    feature_point: str
    axis: tuple[float, float, float]
    practical_range: tuple[int, int] | None

    @property
    def high_level(self) -> bool:
        return self.num in HIGH_LEVEL

    @property
    def is_rotation(self) -> bool:
        return self.unit == "AU"


def _load_table() -> Mapping[int, Fap]:
    text = resources.files("fapreview.core").joinpath("data/faps.csv").read_text("utf-8")
    table: dict[int, Fap] = {}
    for row in csv.DictReader(text.splitlines()):
        lo, hi = row["practical_min"], row["practical_max"]
        fap = Fap(
            num=int(row["num"]),
            name=row["name"],
            unit=row["unit"],  # type: ignore[arg-type]
            unidirectional=row["direction"] == "U",
            positive=row["positive"],
            group=int(row["group"]),
            feature_point=row["feature_point"],
            axis=tuple(float(v) for v in row["axis"].split()),  # type: ignore[arg-type]
            practical_range=(int(lo), int(hi)) if lo and hi else None,
        )
        table[fap.num] = fap
    if sorted(table) != list(range(1, N_FAPS + 1)):
        raise FapreviewError("the packaged FAP table does not hold FAPs 1-68 exactly once")
    return MappingProxyType(table)


#: FAP number -> :class:`Fap`, for all 68.
FAPS: Mapping[int, Fap] = _load_table()
#: Names -> numbers, so that files and users may say ``open_jaw`` for 3.
FAP_BY_NAME: Mapping[str, int] = MappingProxyType({f.name: n for n, f in FAPS.items()})
#: FAPs whose value cannot be negative (3, 14, 41, 42, 47).
UNIDIRECTIONAL: frozenset[int] = frozenset(n for n, f in FAPS.items() if f.unidirectional)
#: The low-level FAPs, 3-68.
LOW_LEVEL: tuple[int, ...] = tuple(range(3, N_FAPS + 1))


def fap_number(key: int | str) -> int:
    """Accept a FAP as a number, a numeric string or a standard name."""
    digits = key.strip().lstrip("Ff") if isinstance(key, str) else ""
    if isinstance(key, bool):
        raise FapreviewError(f"{key!r} is not a FAP")
    if isinstance(key, int):
        num = key
    elif digits.isascii() and digits.isdigit() and len(digits) < 10:
        num = int(digits)
    elif isinstance(key, str) and key in FAP_BY_NAME:
        num = FAP_BY_NAME[key]
    else:
        raise FapreviewError(f"{brief(key)} is not a FAP number (1-68) or name")
    if num not in FAPS:
        raise FapreviewError(f"FAP {num} does not exist: FAPs are numbered 1-68")
    return num


@dataclass(frozen=True)
class Fapu0:
    """The neutral-face distances that FAPU are made of, in model units (metres for our head).

    ``IRISD0`` is per eye in the standard's definition (3.1.y - 3.3.y = 3.2.y - 3.4.y); real meshes
    are not perfectly symmetric, so both eyes are kept and :meth:`unit` gives each side its own.
    """

    IRISD0_left: float
    IRISD0_right: float
    ES0: float
    ENS0: float
    MNS0: float
    MW0: float

    @property
    def IRISD0(self) -> float:
        return (self.IRISD0_left + self.IRISD0_right) / 2.0

    def as_dict(self) -> dict[str, float]:
        return {
            "IRISD0": self.IRISD0,
            "IRISD0_left": self.IRISD0_left,
            "IRISD0_right": self.IRISD0_right,
            "ES0": self.ES0,
            "ENS0": self.ENS0,
            "MNS0": self.MNS0,
            "MW0": self.MW0,
        }

    def unit(self, fap: int) -> float:
        """Model units (or radians, for AU) moved by a value of 1 of this FAP: FAPU0 / 1024."""
        info = FAPS[fap]
        if info.unit == "AU":
            return ANGLE_UNIT
        if info.unit == "IRISD":
            # Odd-numbered eyelid and pupil FAPs are the left eye's (19, 21, 29), even the right's.
            base = self.IRISD0_left if fap % 2 == 1 else self.IRISD0_right
        elif info.unit == "-":
            raise FapreviewError(f"FAP {fap} ({info.name}) is high level and has no unit")
        else:
            base = getattr(self, f"{info.unit}0")
        return base / FAPU_STEPS


def _y(points: Mapping[str, np.ndarray], fp: str) -> float:
    return float(points[fp][1])


def _x(points: Mapping[str, np.ndarray], fp: str) -> float:
    return float(points[fp][0])


FAPU_POINTS: tuple[str, ...] = ("3.1", "3.2", "3.3", "3.4", "3.5", "3.6", "9.15", "2.2", "8.3", "8.4")


def fapu0_from_points(points: Mapping[str, np.ndarray | tuple[float, float, float]]) -> Fapu0:
    """FAPU0 from feature-point coordinates (MPEG-4 axes), by the standard's definitions:
    IRISD0 = 3.1.y - 3.3.y (left) and 3.2.y - 3.4.y (right), ES0 = 3.5.x - 3.6.x,
    ENS0 = mean(3.5.y, 3.6.y) - 9.15.y, MNS0 = 9.15.y - 2.2.y, MW0 = 8.3.x - 8.4.x.

    Every distance must come out positive; a negative one means swapped sides or a point on the
    wrong feature, which would silently turn every FAP of that unit around.
    """
    missing = [fp for fp in FAPU_POINTS if fp not in points]
    if missing:
        raise FapreviewError(f"FAPU need feature points {', '.join(missing)}, which are missing")
    pts = {k: np.asarray(v, dtype=float) for k, v in points.items()}
    values = Fapu0(
        IRISD0_left=_y(pts, "3.1") - _y(pts, "3.3"),
        IRISD0_right=_y(pts, "3.2") - _y(pts, "3.4"),
        ES0=_x(pts, "3.5") - _x(pts, "3.6"),
        ENS0=(_y(pts, "3.5") + _y(pts, "3.6")) / 2.0 - _y(pts, "9.15"),
        MNS0=_y(pts, "9.15") - _y(pts, "2.2"),
        MW0=_x(pts, "8.3") - _x(pts, "8.4"),
    )
    for name, value in values.as_dict().items():
        if not math.isfinite(value) or value <= 0:
            raise FapreviewError(
                f"FAPU0 {name} = {value:g} from the feature points: it must be positive "
                "(check that left is +x, up is +y and the points sit on their features)"
            )
    return values
