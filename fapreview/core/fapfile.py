"""ASCII `.fap` files, as MPEG-4 players (Greta, Xface, VREng...) read them.

The writer emits the subset every examined reader agrees on: header
``2.1 <name> <fps> <frames>`` of at most 78 characters (an ASCII name, cut to fit), then per frame
68 mask flags and ``<frame> <values>``; integers only, frames 0..N-1 (at most 65,535), FAPs 1 and 2
off, no comments or blank lines, LF line ends. A player target (:mod:`fapreview.core.players`)
adds its own rule: the xface target writes every lip partner Xface would fill, the greta target
only 25 fps. The reader is strict but accepts every valid file, including comments before the
header, CRLF line ends and the sub-fields of FAP 1 (4 integers) and FAP 2 (6 integers); read as
Xface reads (``player="xface"``), it takes decimal values too.
"""

from __future__ import annotations

import os
import re
import secrets
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from .animation import DEFAULT_FPS, MAX_FRAMES, Timing, TimingError, check_fps
from .datafile import read_bytes
from .errors import FapFileError, brief
from .faps import FAPS, HIGH_LEVEL, N_FAPS, UNIDIRECTIONAL
from .names import ascii_token, cut_to
from .players import (Player, check_frame_count, check_player, check_player_fps,
                      xface_file_values)
from .values import BOUNDS, beyond_bound, check_values, fap_value

VERSION = "2.1"
#: The sub-fields of the high-level FAPs in a value line, each with its legal range
#: (reference mpeg4.md 1.1): FAP 1 viseme, FAP 2 expression.
SUBFIELD_RANGES: Mapping[int, tuple[tuple[str, int, int], ...]] = {
    1: (("viseme_select1", 0, 14), ("viseme_select2", 0, 14), ("viseme_blend", 0, 63),
        ("viseme_def", 0, 1)),
    2: (("expression_select1", 0, 6), ("expression_intensity1", 0, 63),
        ("expression_select2", 0, 6), ("expression_intensity2", 0, 63), ("init_face", 0, 1),
        ("expression_def", 0, 1)),
}
#: Sub-field counts of the high-level FAPs (viseme, expression) in a value line.
SUBFIELDS = {fap: len(fields) for fap, fields in SUBFIELD_RANGES.items()}
#: VREng reads the header into 80 bytes: 78 characters with its newline and terminator.
MAX_HEADER = 78
#: The largest `.fap` file read: more than the longest animation the writer makes (MAX_FRAMES
#: frames of every FAP), and a stop for an endless stream.
MAX_FAP_BYTES = 128 * 2**20
_INT = re.compile(r"[+-]?[0-9]+\Z")
#: A value as Xface reads it (a float): 12, -0.5, 1e-30.
_DECIMAL = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]{1,3})?\Z")
#: Integers longer than this are refused as such (Python converts at most 4300 digits).
MAX_DIGITS = 4000
_VERSION = re.compile(r"[0-9]+\.[0-9]+\Z")


@dataclass(frozen=True)
class Frame:
    """One frame as a player reads it: its mask and the values of the FAPs it masks."""

    number: int
    mask: tuple[bool, ...]  # 68 flags, index 0 = FAP 1
    values: Mapping[int, float]  # low-level FAP -> value, for masked FAPs 3-68 (int but for
    # a file read as Xface reads it, which may hold decimals)
    high_level: Mapping[int, tuple[int, ...]]  # FAP 1 / 2 -> their sub-fields, when masked


@dataclass(frozen=True)
class FapSequence:
    """A whole file: its header's fields and its frames, in order. ``name`` is the header's
    one token; ``fps`` a whole number, as every player reads it."""

    version: str
    name: str
    fps: int
    frames: tuple[Frame, ...]

    @property
    def seconds(self) -> float:
        """How long a player plays it."""
        return len(self.frames) / self.fps


def header_line(name: str, fps: int, n_frames: int) -> str:
    """``2.1 <name> <fps> <frames>`` in at most :data:`MAX_HEADER` characters: the name as one
    ASCII token, cut to fit (and then ending in a digest of the whole, so that names cut to fit
    stay distinct)."""
    tail = f" {fps} {n_frames}"
    budget = MAX_HEADER - len(VERSION) - 1 - len(tail)
    token = ascii_token(name) if name.strip() else "fapreview"
    return f"{VERSION} {cut_to(token, budget)}{tail}"


def _check_values(values: Mapping[int, int]) -> dict[int, int]:
    out: dict[int, int] = {}
    for fap, value in values.items():
        if isinstance(fap, bool) or not isinstance(fap, int) or fap not in FAPS:
            raise FapFileError(f"FAP {fap!r} does not exist (FAPs are 1-68)")
        if fap in HIGH_LEVEL:
            raise FapFileError(f"FAP {fap} ({FAPS[fap].name}) is high level; write FAPs 3-68")
        value = fap_value(fap, value, f"FAP {fap}: the value", FapFileError)
        if fap in UNIDIRECTIONAL and value < 0:  # what the reader refuses is never written
            raise FapFileError(f"FAP {fap} ({FAPS[fap].name}) is unidirectional and cannot be "
                               f"{value}")
        out[fap] = int(value)
    return dict(sorted(out.items()))


def _frame_lines(number: int, values: Mapping[int, float], mask: set[int]) -> list[str]:
    flags = " ".join("1" if n in mask else "0" for n in range(1, N_FAPS + 1))
    line = " ".join([str(number)] + [str(values.get(n, 0)) for n in sorted(mask)])
    return [flags, line]


def format_frames(name: str, frames: list[Mapping[int, int]], fps: int = DEFAULT_FPS,
                  player: Player = "generic") -> str:
    """A `.fap` text of several frames for ``player`` (:mod:`fapreview.core.players`); every
    frame masks the FAPs used by any frame."""
    try:
        check_fps(fps)
    except TimingError as err:
        raise FapFileError(str(err)) from None
    check_player_fps(check_player(player), fps)
    if not frames:
        raise FapFileError("a .fap file needs at least one frame")
    check_frame_count(len(frames), fps)
    checked: list[Mapping[int, float]] = [_check_values(f) for f in frames]
    if player == "xface":
        checked = [xface_file_values(f) for f in checked]  # type: ignore[arg-type]
    mask = set().union(*(f.keys() for f in checked))
    lines = [header_line(name, fps, len(checked))]
    for i, values in enumerate(checked):
        lines += _frame_lines(i, values, mask)
    return "\n".join(lines) + "\n"


def format_static(name: str, values: Mapping[int, int], fps: int = DEFAULT_FPS,
                  player: Player = "generic") -> str:
    """A static expression: one frame."""
    return format_frames(name, [values], fps, player)


def format_sequence(name: str, values: Mapping[int, int], fps: int = DEFAULT_FPS,
                    onset: float = 0.5, apex: float = 1.0, offset: float = 0.5,
                    player: Player = "generic") -> str:
    """The animated expression: neutral, up to ``values`` (linear onset), held, back down; the
    frames of :class:`~fapreview.core.animation.Timing`, which the app and clips play too."""
    frames = Timing(fps, onset, apex, offset).frames(_check_values(values))
    return format_frames(name, frames, fps, player)  # type: ignore[arg-type]


def format_expression(name: str, values: Mapping[int, int], animated: bool = False,
                      fps: int = DEFAULT_FPS, onset: float = 0.5, apex: float = 1.0,
                      offset: float = 0.5, player: Player = "generic") -> str:
    """The static expression, or with ``animated`` its onset-apex-offset sequence, for
    ``player``: the choices the command line and the export both offer."""
    if animated:
        return format_sequence(name, values, fps, onset, apex, offset, player)
    return format_static(name, values, fps, player)


def write_text_atomic(path: str | Path, text: str, encoding: str = "ascii") -> None:
    """Write ``text`` (its lines ended by ``\\n`` as given) atomically: :func:`write_bytes_atomic`."""
    write_bytes_atomic(path, text.encode(encoding))


def write_bytes_atomic(path: str | Path, data: bytes) -> None:
    """Write ``data`` next to ``path`` then rename, so a failure never leaves half a file. The
    file gets the mode every new file gets (0666 less the umask: 0644 as a rule), as the export's
    files do."""
    target = Path(path)
    tmp = (target.parent or Path(".")) / f".{target.name}.{secrets.token_hex(6)}.tmp"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


# --- reading -----------------------------------------------------------------------------------


def _ints(tokens: list[str], path: str | None, lineno: int, what: str,
          decimals: bool = False) -> list[float]:
    """The numbers of a line: integers, or with ``decimals`` (a file read as Xface reads it)
    decimals too, such as the xface target's 1e-30."""
    out: list[float] = []
    for tok in tokens:  # one match per token: a file may hold millions of them
        if not _INT.match(tok):
            if not _DECIMAL.match(tok):
                raise FapFileError(f"{what}: {brief(tok)} is not an integer", path, lineno)
            if decimals:
                out.append(float(tok))
                continue
            raise FapFileError(f"{what}: {brief(tok)} is not an integer (a file for Xface? read "
                               "it as Xface does)", path, lineno).answered_by("player=xface")
        if len(tok) > MAX_DIGITS:
            raise FapFileError(f"{what}: an integer of {len(tok)} digits is beyond every FAP's "
                               "bound", path, lineno)
        out.append(int(tok))
    return out


def parse_fap(text: str, path: str | None = None, player: Player = "generic") -> FapSequence:
    """Parse a `.fap` text; a malformed one raises :class:`FapFileError` with the line number.
    ``player="xface"`` reads it as Xface does, which takes decimal values too."""
    decimals = check_player(player) == "xface"
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()  # the final newline
    lines = [ln[:-1] if ln.endswith("\r") else ln for ln in lines]
    i = 0
    while i < len(lines) and (lines[i].lstrip().startswith("#") or not lines[i].strip()):
        i += 1  # comments (and blank lines) before the header
    if i == len(lines):
        raise FapFileError("the file is empty: no header line", path)
    version, name, fps, count = _header(lines[i], path, i + 1)
    body = lines[i + 1:]
    first = i + 2  # line number of body[0]
    end = len(body)
    while end > 0 and not body[end - 1].strip():
        end -= 1
    if end < len(body):
        raise FapFileError("blank line at the end of the file: a .fap file ends with its last "
                           "value line (players such as VREng and Greta break on blank lines)",
                           path, first + end)
    frames: list[Frame] = []
    for j in range(0, len(body), 2):
        mask = _mask(body[j], path, first + j)
        if j + 1 >= len(body):
            raise FapFileError("the file ends after a mask line: its value line is missing",
                               path, first + j)
        frames.append(_frame(mask, body[j + 1], len(frames), path, first + j + 1, decimals))
    if len(frames) != count:
        raise FapFileError(f"the header says {count} frames, the file holds {len(frames)}",
                           path, i + 1)
    return FapSequence(version, name, fps, tuple(frames))


def _header(line: str, path: str | None, lineno: int) -> tuple[str, str, int, int]:
    """(version, name, frame rate, frame count) of the header line, by the writer's rules."""
    header = line.split()
    if len(header) != 4:
        raise FapFileError(f"the header must be '<version> <name> <fps> <frames>', got "
                           f"{brief(line)}", path, lineno)
    version, name, fps_text, count_text = header
    if not _VERSION.match(version):
        raise FapFileError(f"the version {brief(version)} is not a version number such as 2.1",
                           path, lineno)
    try:
        fps = check_fps(int(fps_text) if _INT.match(fps_text) and len(fps_text) < 20 else fps_text)
    except TimingError as err:
        raise FapFileError(str(err), path, lineno) from None
    if not _INT.match(count_text) or count_text.startswith("-") or not count_text.strip("+0"):
        raise FapFileError(f"the frame count {brief(count_text)} is not a whole number >= 1",
                           path, lineno)
    if len(count_text) > 20 or int(count_text) > MAX_FRAMES:
        raise FapFileError(f"the header says {brief(count_text)} frames; fapreview reads at most "
                           f"{MAX_FRAMES} (3 minutes at the highest frame rate)", path, lineno)
    return version, name, fps, int(count_text)


def _mask(line: str, path: str | None, lineno: int) -> tuple[bool, ...]:
    """The 68 flags of a mask line."""
    if not line.strip():
        raise FapFileError("blank line where a mask line was expected", path, lineno)
    if line.lstrip().startswith("#"):
        raise FapFileError("comment after the header (players accept them only before it)",
                           path, lineno)
    flags = line.split()
    if len(flags) != N_FAPS:
        raise FapFileError(f"a mask line has 68 flags, this one has {len(flags)}", path, lineno)
    if any(f not in ("0", "1") for f in flags):
        bad = next(f for f in flags if f not in ("0", "1"))
        raise FapFileError(f"mask flags are 0 or 1, got {brief(bad)}", path, lineno)
    return tuple(f == "1" for f in flags)


def _frame(mask: tuple[bool, ...], line: str, expected: int, path: str | None, lineno: int,
           decimals: bool = False) -> Frame:
    """One frame from its mask and its value line: the frame number, then the value (or, for the
    high-level FAPs, the subfields) of each FAP the mask sets, in FAP order."""
    if not line.strip():
        raise FapFileError("blank line where a value line was expected", path, lineno)
    tokens = _ints(line.split(), path, lineno, "value line", decimals)
    number, rest = tokens[0], tokens[1:]
    if not isinstance(number, int):
        raise FapFileError(f"frame number {brief(number)} is not an integer", path, lineno)
    if number != expected:
        raise FapFileError(f"frame number {brief(number)}, expected {expected} (frames are "
                           "numbered 0, 1, ... in order)", path, lineno)
    values: dict[int, float] = {}
    high: dict[int, tuple[int, ...]] = {}
    pos = 0
    for fap in (f for f in range(1, N_FAPS + 1) if mask[f - 1]):
        width = SUBFIELDS.get(fap, 1)
        if pos + width > len(rest):
            raise FapFileError(
                f"frame {number}: the mask sets {sum(mask)} FAPs but the values stop at "
                f"FAP {fap}", path, lineno)
        if fap in SUBFIELDS:
            high[fap] = tuple(rest[pos:pos + width])  # type: ignore[arg-type]
            problem = _subfield_problem(fap, high[fap])
        else:
            values[fap] = rest[pos]
            problem = _value_problem(fap, rest[pos])
        if problem:
            raise FapFileError(f"frame {number}: {problem}", path, lineno)
        pos += width
    if pos != len(rest):
        raise FapFileError(f"frame {number}: {len(rest) - pos} more values than the mask sets",
                           path, lineno)
    return Frame(number, mask, values, high)


def _value_problem(fap: int, value: float) -> str | None:
    if -BOUNDS[fap] <= value <= BOUNDS[fap] and (value >= 0 or fap not in UNIDIRECTIONAL):
        return None  # the common case, without building a message
    if fap in UNIDIRECTIONAL and value < 0:
        return f"FAP {fap} ({FAPS[fap].name}) is unidirectional but is {brief(value)}"
    return beyond_bound(fap, value)


def _subfield_problem(fap: int, fields: tuple[int, ...]) -> str | None:
    for (name, lo, hi), value in zip(SUBFIELD_RANGES[fap], fields, strict=True):
        if not isinstance(value, int) or not lo <= value <= hi:
            return (f"FAP {fap} ({FAPS[fap].name}): {name} is {brief(value)}, "
                    f"outside {lo}-{hi}")
    return None


def high_level_notes(seq: FapSequence) -> dict[int, str]:
    """FAP -> why, for the high-level FAPs (1 viseme, 2 expression) that ``seq`` masks: legal,
    but players disagree on how many sub-fields they hold, and fapreview shows neither."""
    used = sorted({f for frame in seq.frames for f in frame.high_level})
    return {f: (f"a high-level FAP, which fapreview does not show and players read differently "
                f"(Greta reads one integer, Xface and old Greta {SUBFIELDS[f]}); fapreview's writer "
                "omits FAPs 1 and 2") for f in used}


def fap_warnings(seq: FapSequence) -> list[str]:
    """What is legal but odd in a file read: a version other than 2.1, the high-level FAPs, and
    values far outside their practical range (each once)."""
    out = []
    if seq.version != VERSION:
        out.append(f"version {seq.version}: players expect {VERSION} (VREng divides the values of "
                   "a 2.0 file by 20, visage warns unless 2.2)")
    out += [f"FAP {f} ({FAPS[f].name}) is masked: {why}" for f, why in high_level_notes(seq).items()]
    peak: dict[int, float] = {}
    for frame in seq.frames:
        for fap, value in frame.values.items():
            if abs(value) > abs(peak.get(fap, 0)):
                peak[fap] = value
    return out + check_values({fap: int(value) for fap, value in peak.items()})


def read_fap(path: str | Path, player: Player = "generic") -> FapSequence:
    """A `.fap` file, read through :func:`~fapreview.core.datafile.read_bytes` (at most
    :data:`MAX_FAP_BYTES`) and :func:`parse_fap` (as ``player`` reads it)."""
    file = Path(path)
    raw = read_bytes(file, ".fap file", lambda message: FapFileError(message, str(file)),
                     MAX_FAP_BYTES)
    try:
        text = raw.decode("ascii")
    except UnicodeDecodeError as err:
        line = raw[: err.start].count(b"\n") + 1
        raise FapFileError("not an ASCII text file", str(file), line) from None
    return parse_fap(text, str(file), player)
