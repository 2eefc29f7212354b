"""The engines' formats on the command line: ``export --format gltf|arkit|facs`` and
``fap convert``. The engines are imported when a command runs, so that other commands start
without the face."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

from ..core.animation import Timing
from ..core.errors import FapreviewError
from .common import add_animation_options

if TYPE_CHECKING:
    from ..engines.export import EngineExport
    from ..review.store import Store

#: The formats of ``export`` (fap: the store's own export, always written) and of ``fap convert``.
EXPORT_FORMATS = ("fap", "gltf", "arkit", "facs")
ENGINE_FORMATS = EXPORT_FORMATS[1:]


def _formats(values: list[str] | None, default: tuple[str, ...], allowed: tuple[str, ...]) -> tuple[str, ...]:
    """``--format a --format b`` or ``--format a,b``, each known."""
    out: list[str] = []
    for value in values or default:
        for part in filter(None, (p.strip().lower() for p in value.split(","))):
            if part not in allowed:
                raise FapreviewError(f"--format {part!r}: use {', '.join(allowed)}")
            out.append(part)
    return tuple(dict.fromkeys(out))


def add_engine_options(p: argparse.ArgumentParser, formats: tuple[str, ...]) -> None:
    p.add_argument("--format", action="append", metavar="|".join(formats),
                   help="what to write (repeatable, or comma-separated): "
                        + ("fap: the .fap files, profiles.json and summary.csv (always written); " if "fap" in formats
                           else "")
                        + "gltf: a .glb of the head with a morph target per expression; arkit: ARKit "
                          "blendshape weights (arkit.json) and a Live Link Face CSV per take; facs: FACS "
                          "action units (facs.json, facs.csv)")
    p.add_argument("--each-sample", action="store_true",
                   help="gltf/arkit/facs: also each approved sample, beside its profile's range centres")
    p.add_argument("--mesh", metavar="DIR", help="gltf: a head directory (default: the MakeHuman head)")


def register_fap(fsub: argparse._SubParsersAction) -> None:
    """``fap convert`` under the core's ``fap``."""
    c = fsub.add_parser("convert", help="a .fap file, a candidates file or a profile set into glTF, "
                                        "ARKit or FACS files")
    c.add_argument("file", metavar="FILE", help="a .fap file, generate --json's output, or a profile set "
                                                "(an export's profiles.json)")
    c.add_argument("-o", "--out", required=True, metavar="DIR", help="a new or empty folder")
    add_engine_options(c, ENGINE_FORMATS)
    add_animation_options(c)
    c.set_defaults(func=cmd_fap_convert)


def timing_from_args(args: argparse.Namespace) -> Timing:
    """The takes' timing (``--fps --onset --apex --offset``), checked before anything is made."""
    return Timing(args.fps, args.onset, args.apex, args.offset)


def cmd_fap_convert(args: argparse.Namespace) -> int:
    from ..engines.convert import convert_to

    formats = _formats(args.format, (), ENGINE_FORMATS)
    if not formats:
        raise FapreviewError(f"fap convert writes {', '.join(ENGINE_FORMATS)}: name at least one with --format")
    done = convert_to(args.file, args.out, formats, timing_from_args(args), args.animated, args.each_sample,
                      args.mesh)
    print_drawn_as(done.files.drawn_as)
    print(f"wrote {len(done.files.contents)} files to {done.out_dir}: {len(done.expressions)} expressions "
          f"of {done.source} ({', '.join(formats)}): {', '.join(sorted(done.files.contents))}")
    return 0


def export_formats(args: argparse.Namespace) -> tuple[str, ...]:
    """The engines' formats ``export --format`` names (fap is always written)."""
    return tuple(f for f in _formats(args.format, ("fap",), EXPORT_FORMATS) if f != "fap")


def cmd_export_engines(args: argparse.Namespace, store: Store) -> EngineExport:
    """``export`` with engines' formats: the store's export with their files, written."""
    from ..engines.export import export_engines

    done = export_engines(store, args.out, args.policy, export_formats(args), timing_from_args(args),
                          args.animated, args.player, args.each_sample, args.mesh)
    print_drawn_as(done.drawn_as)
    return done


def print_drawn_as(drawn_as: Mapping[str, Sequence[str]]) -> None:
    """One warning per morph target the head drew otherwise than asked (as its renders warn)."""
    for target, notes in drawn_as.items():
        if notes:
            print(f"fapreview: warning: {target} is drawn as its renders are: {'; '.join(notes)}",
                  file=sys.stderr)
