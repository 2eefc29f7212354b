"""Which skin each FAP moves, as a table: a feature point, a reach and a region per FAP.

MPEG-4 fixes only where each FAP's feature point goes (``value x FAPU0/1024`` along the FAP's
positive direction); how the skin round it follows is the player's choice. Here it follows the
raised-cosine zones of Xface (weight 1 at the feature point, falling smoothly to 0 at a radius)
inside soft region masks (``regions.py``), so that upper-lip FAPs leave the lower lip alone,
upper-lid FAPs the lower lid, and left FAPs the right side. The table is data rather than code so
that one place says, per FAP, what a reviewer should expect to see move.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from ..core.faps import FAPS
from .featurepoints import BROW_FAPS

#: FAPs that no head of this kind can show, and why (reported, never silently dropped).
CANNOT_SHOW: Mapping[int, str] = MappingProxyType({
    1: "high-level viseme: not rendered (give low-level FAPs)",
    2: "high-level expression: not rendered (give low-level FAPs)",
    29: "pupil dilation: the iris and pupil are a texture",
    30: "pupil dilation: the iris and pupil are a texture",
    65: "ears: not rigged on this head", 66: "ears: not rigged on this head",
    67: "ears: not rigged on this head", 68: "ears: not rigged on this head",
})
#: open_jaw: a rotation of the jaw about its joint, not a zone.
JAW_ROTATION = 3
#: Jaw translations share the jaw map as their zone.
JAW_TRANSLATIONS = (14, 15)
EYE_ROTATIONS = {23: ("left", "yaw"), 24: ("right", "yaw"), 25: ("left", "pitch"), 26: ("right", "pitch")}
EYE_THRUST = {27: "left", 28: "right"}
HEAD_ROTATIONS = {48: "pitch", 49: "yaw", 50: "roll"}
#: The tongue's FAPs (tip 43-45, body 46, roll 47): shown by a head with a tongue (``tongue.py``).
TONGUE = (43, 44, 45, 46, 47)

#: Reach of a brow raise's zone (x ES0): up the forehead, ~80 mm on the default head.
BROW_REACH = 1.45
#: How far above the brow line the forehead still follows a raise, in ES0 (~65 mm).
FOREHEAD_HEIGHT = 1.1
#: Reach of a cheek lift's zone (x ES0).
CHEEK_REACH = 0.75
#: Share of a cheek lift that the lower lid's margin takes (the rest is taken up by the skin
#: between the cheek bone and the lid bunching up; it must stay well above 1 - distance/lift
#: for the skin not to fold: on the default head 5.3 is 20 mm below the lid, a 400-ENS lift 18 mm).
LID_FOLLOWS_CHEEK = 0.22
#: Beyond this lift (ENS units) the bunched skin under the eye cannot take more: the excess lifts
#: the skin between cheek and lid nearly whole, the lower lid taking LID_FOLLOWS_EXCESS of it
#: (the eye narrows, as in a strong smile) instead of the skin folding under the eye corner.
CHEEK_KNEE = 250
LID_FOLLOWS_EXCESS = 0.5
#: The excess the zone beyond the knee is shaped for (ENS units): up to 550 in all.
CHEEK_EXCESS = 300


@dataclass(frozen=True)
class Zone:
    """How one skin FAP's influence is built: around feature point ``fp``, radius ``radius`` (in
    units of the FAPU0 named by ``scale``), inside ``mask``; FAPs with the same ``family`` share a
    partition of unity; ``direction`` is "axis" or "lid" (tangent to the eyeball)."""

    fp: str
    radius: float
    scale: str
    mask: str
    family: str | None = None
    direction: str = "axis"
    squash_x: float = 1.0
    kind: str = "raised"  # "raised" (raised cosine), "brow" (brow line + forehead), "cheek", "corner",
    #                       "squeeze" (brow squeeze: compresses the skin between the brows evenly)


def _mouth(z: dict[int, Zone]) -> None:
    # every vertical lip FAP - inner lip (group 2), outer lip (group 8) and the corners - is one
    # family: a partition of unity over all their feature points (masked per lip),
    # so that each point moves exactly by its own FAP whatever its neighbours do, and the lower
    # lip's FAPs do not add up with the corners' or the chin's at the same skin
    for fap, fp in ((4, "2.2"), (8, "2.6"), (9, "2.7"), (51, "8.1"), (55, "8.5"), (56, "8.6")):
        z[fap] = Zone(fp, 0.42, "MW0", "lip_upper", "mouth_y")
    for fap, fp in ((5, "2.3"), (10, "2.8"), (11, "2.9"), (52, "8.2"), (57, "8.7"), (58, "8.8")):
        z[fap] = Zone(fp, 0.42, "MW0", "lip_lower", "mouth_y")
    # the corners reach into the nasolabial region and the cheek (MakeHuman's corner-puller unit)
    for fap, fp, side in ((12, "2.4", "left"), (13, "2.5", "right"), (59, "8.3", "left"), (60, "8.4", "right")):
        z[fap] = Zone(fp, 0.9, "MW0", f"side_{side}", "mouth_y", kind="corner")
    for fap, fp, side in ((6, "2.4", "left"), (7, "2.5", "right"), (53, "8.3", "left"), (54, "8.4", "right")):
        z[fap] = Zone(fp, 0.9, "MW0", f"side_{side}", "lip_x", kind="corner")
    z[16] = Zone("2.3", 0.45, "MW0", "lip_lower")
    z[17] = Zone("2.2", 0.45, "MW0", "lip_upper")
    # the chin boss is not an anchor of the mouth's partition: when depress_chin is not set, the
    # chin's skin must follow a dropped lower lip rather than pin it (which folds it); its own
    # zone is small so that it hardly reaches the lower lip's outer contour (8.2, 11 mm above)
    z[18] = Zone("2.10", 0.3, "MW0", "jaw")


def _eyes_and_brows(z: dict[int, Zone]) -> None:
    # lids: slide over the eyeball
    z[19] = Zone("3.1", 0.32, "ES0", "lid_upper_left", direction="lid", squash_x=0.6)
    z[20] = Zone("3.2", 0.32, "ES0", "lid_upper_right", direction="lid", squash_x=0.6)
    z[21] = Zone("3.3", 0.30, "ES0", "lid_lower_left", direction="lid", squash_x=0.6)
    z[22] = Zone("3.4", 0.30, "ES0", "lid_lower_right", direction="lid", squash_x=0.6)
    # brows: a lateral partition of unity along each brow times a vertical profile that is 1 on
    # the brow line, 0 at the upper lid and fades slowly up the forehead (the frontalis lifts the
    # whole forehead's skin; a short fall-off above the brow folds it for large raises)
    for side, faps in BROW_FAPS.items():
        for fap in faps:
            z[fap] = Zone(FAPS[fap].feature_point, BROW_REACH, "ES0", f"brow_{side}", f"brow_{side}_y",
                          kind="brow")
    z[37] = Zone(FAPS[37].feature_point, 0.4, "ES0", "brow_left", kind="squeeze")
    z[38] = Zone(FAPS[38].feature_point, 0.4, "ES0", "brow_right", kind="squeeze")


def _cheeks_and_nose(z: dict[int, Zone]) -> None:
    # cheeks: 39/40 puff; 41/42 lift the cheek mass, the lower lid following only partly
    z[39] = Zone("5.1", 0.5, "ES0", "cheek_left")
    z[40] = Zone("5.2", 0.5, "ES0", "cheek_right")
    z[41] = Zone("5.3", CHEEK_REACH, "ES0", "side_left", kind="cheek")
    z[42] = Zone("5.4", CHEEK_REACH, "ES0", "side_right", kind="cheek")
    z[61] = Zone("9.1", 0.25, "ENS0", "side_left")
    z[62] = Zone("9.2", 0.25, "ENS0", "side_right")
    z[63] = Zone("9.3", 0.35, "ENS0", "all")
    z[64] = Zone("9.3", 0.35, "ENS0", "all")


def _zones() -> dict[int, Zone]:
    z: dict[int, Zone] = {}
    _mouth(z)
    _eyes_and_brows(z)
    _cheeks_and_nose(z)
    return z


#: FAP -> its skin zone, for every FAP that moves skin through a zone.
ZONES: Mapping[int, Zone] = MappingProxyType(_zones())
