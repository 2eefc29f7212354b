"""ASCII `.fap` files, as MPEG-4 players (Greta, Xface, VREng...) read them.

The writer emits the subset every examined reader agrees on: header
``2.1 <name> <fps> <frames>``, then per frame 68 mask flags and ``<frame> <values>``; integers
only, frames 0..N-1, FAPs 1 and 2 off, no comments or blank lines, LF line ends. The reader is
strict but accepts every valid file, including comments before the header, CRLF line ends and the
sub-fields of FAP 1 (4 integers) and FAP 2 (6 integers).
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from .animation import DEFAULT_FPS, Timing
from .errors import FapFileError
from .faps import FAPS, HIGH_LEVEL, N_FAPS, UNIDIRECTIONAL
from .profile import round_half_away

VERSION = "2.1"
#: Sub-field counts of the high-level FAPs (viseme, expression) in a value line.
SUBFIELDS = {1: 4, 2: 6}
MAX_HEADER = 79  # VREng crashes on a header of 80 characters or more
_INT = re.compile(r"[+-]?\d+\Z")


@dataclass(frozen=True)
class Frame:
    number: int
    mask: tuple[bool, ...]  # 68 flags, index 0 = FAP 1
    values: Mapping[int, int]  # low-level FAP -> value, for masked FAPs 3-68
    high_level: Mapping[int, tuple[int, ...]]  # FAP 1 / 2 -> their sub-fields, when masked


@dataclass(frozen=True)
class FapSequence:
    version: str
    name: str
    fps: float
    frames: tuple[Frame, ...]


def file_token(text: str) -> str:
    """``text`` with every run of characters unsafe in a file name or a header token made ``_``."""
    return re.sub(r"[^A-Za-z0-9_.+-]+", "_", text)


def safe_name(name: str) -> str:
    """A header name token: no white space, short enough for every reader."""
    return (file_token(name.strip()) or "fapreview")[:48]


def _check_values(values: Mapping[int, int]) -> dict[int, int]:
    out: dict[int, int] = {}
    for fap, value in values.items():
        if isinstance(fap, bool) or not isinstance(fap, int) or fap not in FAPS:
            raise FapFileError(f"FAP {fap!r} does not exist (FAPs are 1-68)")
        if fap in HIGH_LEVEL:
            raise FapFileError(f"FAP {fap} ({FAPS[fap].name}) is high level; write FAPs 3-68")
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and math.isfinite(value) and value.is_integer():
                value = int(value)
            else:
                raise FapFileError(f"FAP {fap}: value {value!r} is not an integer")
        if fap in UNIDIRECTIONAL and value < 0:  # what the reader refuses is never written
            raise FapFileError(f"FAP {fap} ({FAPS[fap].name}) is unidirectional and cannot be "
                               f"{value}")
        out[fap] = int(value)
    return dict(sorted(out.items()))


def _frame_lines(number: int, values: Mapping[int, int], mask: set[int]) -> list[str]:
    flags = " ".join("1" if n in mask else "0" for n in range(1, N_FAPS + 1))
    line = " ".join([str(number)] + [str(values.get(n, 0)) for n in sorted(mask)])
    return [flags, line]


def format_frames(name: str, frames: list[Mapping[int, int]], fps: int = DEFAULT_FPS) -> str:
    """A `.fap` text of several frames; every frame masks the FAPs used by any frame."""
    if isinstance(fps, bool) or not isinstance(fps, int) or not 1 <= fps <= 1000:
        raise FapFileError(f"fps must be a whole number 1-1000 (players read it as one), got {fps!r}")
    if not frames:
        raise FapFileError("a .fap file needs at least one frame")
    checked = [_check_values(f) for f in frames]
    mask = set().union(*(f.keys() for f in checked))
    header = f"{VERSION} {safe_name(name)} {fps} {len(checked)}"
    assert len(header) <= MAX_HEADER, header
    lines = [header]
    for i, values in enumerate(checked):
        lines += _frame_lines(i, values, mask)
    return "\n".join(lines) + "\n"


def format_static(name: str, values: Mapping[int, int], fps: int = DEFAULT_FPS) -> str:
    """A static expression: one frame."""
    return format_frames(name, [values], fps)


def format_sequence(name: str, values: Mapping[int, int], fps: int = DEFAULT_FPS,
                    onset: float = 0.5, apex: float = 1.0, offset: float = 0.5) -> str:
    """The animated expression: neutral, up to ``values`` (linear onset), held, back down; the
    frames of :class:`~fapreview.core.animation.Timing`, which the app and clips play too."""
    return format_frames(name, Timing(fps, onset, apex, offset).frames(_check_values(values)), fps)


def format_expression(name: str, values: Mapping[int, int], animated: bool = False,
                      fps: int = DEFAULT_FPS, onset: float = 0.5, apex: float = 1.0,
                      offset: float = 0.5) -> str:
    """The static expression, or with ``animated`` its onset-apex-offset sequence: the one
    choice the command line and the export both offer."""
    if animated:
        return format_sequence(name, values, fps, onset, apex, offset)
    return format_static(name, values, fps)


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` next to ``path`` then rename, so a failure never leaves half a file."""
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent or ".")
    try:
        with os.fdopen(fd, "w", encoding="ascii", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


# --- reading -----------------------------------------------------------------------------------


def _ints(tokens: list[str], path: str | None, lineno: int, what: str) -> list[int]:
    out = []
    for tok in tokens:
        if not _INT.match(tok):
            raise FapFileError(f"{what}: {tok!r} is not an integer", path, lineno)
        out.append(int(tok))
    return out


def parse_fap(text: str, path: str | None = None) -> FapSequence:
    """Parse a `.fap` text; a malformed one raises :class:`FapFileError` with the line number."""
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
    frames: list[Frame] = []
    for j in range(0, len(body), 2):
        mask = _mask(body[j], path, first + j)
        if j + 1 >= len(body):
            raise FapFileError("the file ends after a mask line: its value line is missing",
                               path, first + j)
        frames.append(_frame(mask, body[j + 1], len(frames), path, first + j + 1))
    if len(frames) != count:
        raise FapFileError(f"the header says {count} frames, the file holds {len(frames)}",
                           path, i + 1)
    return FapSequence(version, name, fps, tuple(frames))


def _header(line: str, path: str | None, lineno: int) -> tuple[str, str, float, int]:
    """(version, name, frame rate, frame count) of the header line."""
    header = line.split()
    if len(header) != 4:
        raise FapFileError(
            f"the header must be '<version> <name> <fps> <frames>', got {line!r}", path, lineno)
    version, name, fps_text, count_text = header
    try:
        float(version)
    except ValueError:
        raise FapFileError(f"the version {version!r} is not a number (write 2.1)", path, lineno) from None
    try:
        fps = float(fps_text)
    except ValueError:
        raise FapFileError(f"the frame rate {fps_text!r} is not a number", path, lineno) from None
    if not (math.isfinite(fps) and fps > 0):
        raise FapFileError(f"the frame rate must be positive, got {fps_text}", path, lineno)
    if not _INT.match(count_text) or int(count_text) < 1:
        raise FapFileError(f"the frame count {count_text!r} is not a whole number >= 1", path, lineno)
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
        raise FapFileError(f"mask flags are 0 or 1, got {bad!r}", path, lineno)
    return tuple(f == "1" for f in flags)


def _frame(mask: tuple[bool, ...], line: str, expected: int, path: str | None, lineno: int) -> Frame:
    """One frame from its mask and its value line: the frame number, then the value (or, for the
    high-level FAPs, the subfields) of each FAP the mask sets, in FAP order."""
    if not line.strip():
        raise FapFileError("blank line where a value line was expected", path, lineno)
    tokens = _ints(line.split(), path, lineno, "value line")
    number, rest = tokens[0], tokens[1:]
    if number != expected:
        raise FapFileError(f"frame number {number}, expected {expected} (frames are "
                           "numbered 0, 1, ... in order)", path, lineno)
    values: dict[int, int] = {}
    high: dict[int, tuple[int, ...]] = {}
    pos = 0
    for fap in (f for f in range(1, N_FAPS + 1) if mask[f - 1]):
        width = SUBFIELDS.get(fap, 1)
        if pos + width > len(rest):
            raise FapFileError(
                f"frame {number}: the mask sets {sum(mask)} FAPs but the values stop at "
                f"FAP {fap}", path, lineno)
        if fap in SUBFIELDS:
            high[fap] = tuple(rest[pos:pos + width])
        else:
            values[fap] = rest[pos]
            if fap in UNIDIRECTIONAL and rest[pos] < 0:
                raise FapFileError(f"frame {number}: FAP {fap} ({FAPS[fap].name}) is "
                                   f"unidirectional but is {rest[pos]}", path, lineno)
        pos += width
    if pos != len(rest):
        raise FapFileError(f"frame {number}: {len(rest) - pos} more values than the mask sets",
                           path, lineno)
    return Frame(number, mask, values, high)


def read_fap(path: str | Path) -> FapSequence:
    file = Path(path)
    try:
        raw = file.read_bytes()
    except OSError as err:
        raise FapFileError(f"cannot read the file ({err.strerror})", str(file)) from None
    try:
        text = raw.decode("ascii")
    except UnicodeDecodeError as err:
        line = raw[: err.start].count(b"\n") + 1
        raise FapFileError("not an ASCII text file", str(file), line) from None
    return parse_fap(text, str(file))
