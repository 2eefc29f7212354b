"""``fapreview fap convert``: one ``.fap`` file, candidates file or profile set, outside any store,
into the engines' files.

* a ``.fap`` file: each distinct frame but the neutral face is an expression (``NAME/frameK``), and
  the file itself is the take that plays them, at its frame rate;
* a candidates file (``generate --json``): each candidate at its range centres (not reviewed:
  the files say so), optionally each of its samples;
* a profile set (an export's ``profiles.json``, or any library file): each profile at its range
  centres, optionally each approved sample.

The output folder is new or empty, and gets every file or none.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..core.animation import Timing
from ..core.datafile import loads, read_text
from ..core.errors import FapreviewError
from ..core.expressions import Expression, Take, from_fap, from_profiles, from_result, profile_takes
from ..core.fapfile import read_fap
from ..core.jsonio import FORMAT as CANDIDATES_FORMAT
from ..core.jsonio import result_from_dict
from ..core.library import FORMAT as LIBRARY_FORMAT
from ..core.names import ascii_token
from ..review.folder_write import PART, write_folder, write_in_place
from .export import DEFAULT_TIMING
from .files import EngineFiles, check_formats, engine_files


@dataclass(frozen=True)
class Converted:
    """What a conversion read and wrote."""

    source: str  # "fap", "candidates", "profiles"
    expressions: tuple[Expression, ...]
    files: EngineFiles
    out_dir: Path | None = None


def read_expressions(path: str | os.PathLike[str], timing: Timing, each_sample: bool
                     ) -> tuple[str, list[Expression], list[Take], str]:
    """(what the file is, its expressions, their takes, the stem of the glTF file)."""
    file = Path(path)
    if file.suffix.lower() == ".fap":
        seq = read_fap(file)
        expressions, take = from_fap(seq, str(file))
        if not expressions:
            raise FapreviewError(f"{file}: every frame is the neutral face; there is nothing to convert")
        return "fap", expressions, [take] if len(take.frames) > 1 else [], ascii_token(seq.name)
    data = loads(read_text(file, "file to convert", FapreviewError), str(file), FapreviewError)
    fmt = data.get("format") if isinstance(data, dict) else None
    if fmt == CANDIDATES_FORMAT:
        expressions = from_result(result_from_dict(data, str(file)), samples=each_sample)
        kind = "candidates"
    elif fmt == LIBRARY_FORMAT:
        expressions = from_profiles(data, str(file), samples=each_sample)
        kind = "profiles"
    else:
        raise FapreviewError(f"{file}: not a .fap file, a candidates file (generate --json) or a profile "
                             f"set (format {CANDIDATES_FORMAT!r} or {LIBRARY_FORMAT!r})")
    if not expressions:
        raise FapreviewError(f"{file}: holds no candidates to convert")
    return kind, expressions, profile_takes(expressions, timing), ascii_token(file.stem)


def convert(path: str | os.PathLike[str], formats: Sequence[str], timing: Timing = DEFAULT_TIMING,
            animated: bool = False, each_sample: bool = False, mesh_dir: str | None = None) -> Converted:
    """The files of ``formats`` for the file at ``path``, in memory: a profile's take at
    ``timing`` (a ``.fap`` file's at its own), the glTF animations with ``animated``."""
    formats = check_formats(formats)
    if not formats:
        raise FapreviewError("name a format to convert to (gltf, arkit, facs)")
    kind, expressions, takes, stem = read_expressions(path, timing, each_sample)
    made = engine_files(expressions, takes, formats, glb_name=f"{stem}.glb", animated=animated,
                        mesh_dir=mesh_dir, extras={"converted_from": Path(path).name, "kind": kind})
    return Converted(kind, tuple(expressions), made)


def convert_to(path: str | os.PathLike[str], out_dir: str | os.PathLike[str], formats: Sequence[str],
               timing: Timing = DEFAULT_TIMING, animated: bool = False, each_sample: bool = False,
               mesh_dir: str | None = None) -> Converted:
    """:func:`convert`, then write the files into ``out_dir`` (new or empty)."""
    out = Path(out_dir)
    if out.exists() and (not out.is_dir() or any(not PART.match(p.name) for p in out.iterdir())):
        raise FapreviewError(f"{out} exists and is not an empty folder; convert into a new or empty folder")
    done = convert(path, formats, timing, animated, each_sample, mesh_dir)
    if out.is_dir():
        try:
            write_in_place(out, done.files.contents, max(done.files.contents))
        except OSError as err:
            raise FapreviewError(f"cannot write into {out} ({err.strerror or err}); nothing was written") from None
    else:
        write_folder(out, done.files.contents)
    return Converted(done.source, done.expressions, done.files, out)
