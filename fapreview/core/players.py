"""What each player shows of a `.fap` file, beyond reading it value for value, and what fapreview
writes for each (reference mpeg4.md 1 and 4.2).

Greta, Xface and VREng read fapreview's files value for value; what they then show differs:

- **Xface** fills an inner or outer lip FAP that is 0 (absent, or present with the value 0) from
  its partner, both ways for 4<->51 ... 11<->58 and one way for 12->59, 13->60
  (``FAPFile::adjustFAPs``, applied after scaling; the partners share a unit, so the rule is the
  same in FAP units). A profile that sets only FAP 5 moves FAP 52 in Xface too.
- **Greta** plays every file at 25 fps whatever its header says.
- **VREng** keeps the frame count in 16 bits and reads the header into 80 bytes.

:func:`xface_applies` maps values to what Xface applies; the ``xface`` target writes a guard
(:data:`XFACE_ZERO`) for every partner Xface would otherwise fill, so that Xface shows what
fapreview rendered; the renderer's "as Xface shows it" option draws :func:`shown_by`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal

from .errors import PlayerError
from .profile import round_half_away

Player = Literal["generic", "xface", "greta"]
#: The export targets: generic (every player), xface, greta.
PLAYERS: tuple[Player, ...] = ("generic", "xface", "greta")
#: What each target changes, in one line (the command line's help, the export dialog, the README).
TARGETS: Mapping[Player, str] = {
    "generic": "integers, 68 flags, frames 0..N-1: read value for value by Greta, Xface and VREng",
    "xface": "every inner and outer lip partner written, so that Xface fills none of them",
    "greta": "the generic file, at 25 fps only (Greta plays every file at 25 fps)",
}
#: The frame rate Greta plays every file at (``Constants.FRAME_PER_SECOND``).
GRETA_FPS = 25
#: The most frames a file may hold: VREng keeps the frame count in 16 bits.
MAX_FILE_FRAMES = 65_535
#: Xface's inner <-> outer lip partners that it fills both ways, and one way (inner -> outer).
XFACE_BOTH_WAYS: tuple[tuple[int, int], ...] = (
    (4, 51), (5, 52), (6, 53), (7, 54), (8, 55), (9, 56), (10, 57), (11, 58))
XFACE_ONE_WAY: tuple[tuple[int, int], ...] = ((12, 59), (13, 60))
#: What the xface target writes for a partner that must stay still: not 0 (which Xface
#: overwrites) but 1e-30 FAP units, which Xface keeps, and which moves a vertex by about 1e-32 of
#: a model unit: nothing a float32 vertex or a pixel can show. Xface reads values as floats.
XFACE_ZERO = 1e-30


def check_player(player: str) -> Player:
    """``player`` if it is a target fapreview writes for, else a one-line refusal."""
    if player not in PLAYERS:
        raise PlayerError(f"unknown player {player!r}: write for one of {', '.join(PLAYERS)}")
    return player


def check_player_fps(player: Player, fps: int) -> None:
    """The greta target refuses another frame rate than Greta plays: its files would play too
    fast or too slow, with nothing to say so."""
    if player == "greta" and fps != GRETA_FPS:
        raise PlayerError(
            f"Greta plays every .fap file at {GRETA_FPS} fps whatever its header says, so a "
            f"{fps} fps file would play {fps / GRETA_FPS:.2f} times as long as written; "
            f"write for Greta at {GRETA_FPS} fps (or for the generic target)"
        ).answered_by(f"fps={GRETA_FPS}", "player=generic")


def check_frame_count(n_frames: int, fps: int) -> None:
    """At most :data:`MAX_FILE_FRAMES` frames in a file, which VREng can count."""
    if n_frames > MAX_FILE_FRAMES:
        raise PlayerError(
            f"{n_frames} frames: VREng keeps a file's frame count in 16 bits, so a .fap file holds "
            f"at most {MAX_FILE_FRAMES} ({MAX_FILE_FRAMES / fps:.0f} s at {fps} fps); use a lower "
            "frame rate or shorter phases")


def xface_applies(values: Mapping[int, float]) -> dict[int, float]:
    """What Xface applies for one frame of a file holding ``values`` (an absent FAP is 0): each
    lip FAP that is 0 takes its partner's value, both ways for :data:`XFACE_BOTH_WAYS`, inner to
    outer only for :data:`XFACE_ONE_WAY`. FAPs that stay 0 and absent are left out."""
    out = dict(values)
    for inner, outer in XFACE_BOTH_WAYS:
        a, b = out.get(inner, 0), out.get(outer, 0)
        if b != 0 and a == 0:
            out[inner] = b
        elif a != 0 and b == 0:
            out[outer] = a
    for inner, outer in XFACE_ONE_WAY:
        if out.get(inner, 0) != 0 and out.get(outer, 0) == 0:
            out[outer] = out[inner]
    return out


def xface_file_values(values: Mapping[int, int]) -> dict[int, float]:
    """The values to write so that Xface applies ``values``: each partner that Xface would fill
    is written as :data:`XFACE_ZERO` (FAPs that are 0 and have no moving partner need nothing)."""
    out: dict[int, float] = dict(values)
    for fap, shown in xface_applies(values).items():
        if shown != 0 and values.get(fap, 0) == 0:
            out[fap] = XFACE_ZERO
    return dict(sorted(out.items()))


def shown_by(player: Player, values: Mapping[int, float]) -> dict[int, int]:
    """What ``player`` shows for a frame of these values, as whole FAP values for the renderer:
    Xface's partner rule applied; generic and Greta show the values as they are."""
    shown = xface_applies(values) if player == "xface" else dict(values)
    return {f: round_half_away(v) for f, v in sorted(shown.items())}


def filled_by_xface(values: Mapping[int, float]) -> dict[int, int]:
    """FAP -> the partner whose value Xface gives it, for the FAPs Xface fills in ``values`` (what
    "as Xface shows it" tells the expert)."""
    shown = xface_applies(values)
    partners = {**{o: i for i, o in XFACE_BOTH_WAYS}, **{i: o for i, o in XFACE_BOTH_WAYS},
                **{o: i for i, o in XFACE_ONE_WAY}}
    return {f: partners[f] for f, v in sorted(shown.items())
            if v != 0 and values.get(f, 0) == 0}
