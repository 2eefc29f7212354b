"""Sub-commands of the face layer: ``mesh info``, ``render`` and ``sheet``.

Every FAP the head cannot show and every implausible value is printed (on stderr), so that a
render never hides what it left out.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from collections.abc import Mapping
from pathlib import Path

from ..core import jsonio
from ..core.errors import FapreviewError, brief
from ..core.fapfile import high_level_notes, read_fap
from ..core.faps import FAPS, fap_number
from ..core.generate import Candidate, Result
from ..core.profile import centre_values
from .common import (add_animation_options, add_request_options, add_source_options,
                     result_from_args, sources_from_args)


def register(sub: argparse._SubParsersAction) -> None:
    """Add this layer's sub-commands to the fapreview parser."""
    p = sub.add_parser("mesh", help="the head asset")
    msub = p.add_subparsers(dest="mesh_command", metavar="ACTION", required=True)
    info = msub.add_parser("info", help="sizes, FAPU0 and feature points of the head")
    info.add_argument("--mesh", metavar="DIR", help="a head directory (default: the MakeHuman head)")
    info.add_argument("--points", action="store_true", help="list every feature point and how it was chosen")
    info.set_defaults(func=cmd_mesh_info)
    check = msub.add_parser("check", help="the mesh check: faults of the face over every archetype, "
                                          "lexicon word and FAP alone (exit 1 on a fault in an archetype's ranges)")
    check.add_argument("--mesh", metavar="DIR", help="a head directory (default: the MakeHuman head)")
    add_source_options(check)
    check.add_argument("--no-render", action="store_true",
                       help="skip the low-resolution renders that look for background through the face")
    check.add_argument("--write-limits", action="store_true",
                       help="measure the range each FAP shows alone without a fault and store it beside the "
                            "head (limits.json), then check")
    check.add_argument("--all", action="store_true", help="list every case with a fault, not only the worst")
    check.set_defaults(func=cmd_mesh_check)

    p = sub.add_parser("render", help="render a word, a point, a .fap or a JSON result on the head")
    add_request_options(p)
    p.add_argument("--fap", metavar="FILE", help="render a frame of this .fap file")
    p.add_argument("--frame", type=int, default=0, help="frame of --fap to render (0)")
    p.add_argument("--json", metavar="FILE", help="render a candidate of this JSON result (generate --json)")
    p.add_argument("--values", metavar="F:V,...", help="render these FAP values, e.g. 3:400,open_jaw:200")
    p.add_argument("--candidate", default="0", metavar="M", help="candidate index or id (0)")
    p.add_argument("--sample", type=int, default=1, metavar="K",
                   help="Gaussian sample 1..N of the candidate; 0 = the centres of its ranges (1)")
    _add_image_options(p)
    p.add_argument("--mode", choices=("expression", "pair", "heatmap", "difference"),
                   default="expression",
                   help="the expression, neutral beside expression, a displacement heat map, or "
                        "the heat map of where the face differs from --base")
    p.add_argument("--pair-view", dest="mode", action="store_const", const="pair",
                   help="same as --mode pair")
    p.add_argument("--heatmap", dest="mode", action="store_const", const="heatmap",
                   help="same as --mode heatmap")
    p.add_argument("--heat-max", type=float, metavar="MM", help="top of the heat map's scale in mm")
    p.add_argument("--base", metavar="F:V,...|centres",
                   help="with --mode difference: the values the face is compared with (as --values), "
                        "or 'centres': the candidate's range centres")
    p.add_argument("--as-player", choices=("generic", "xface"), default="generic",
                   help="draw what this player shows of the values: xface fills each inner or outer "
                        "lip FAP that is 0 from its partner, as Xface does (generic)")
    add_animation_options(p)
    p.add_argument("--animate", dest="animated", action="store_true",
                   help="the onset-apex-offset clip the animated .fap files hold: -o clip.mp4, "
                        "clip.gif or a new folder of PNG frames")
    p.add_argument("-o", "--out", required=True, metavar="OUT.png")
    p.set_defaults(func=cmd_render)

    p = sub.add_parser("sheet", help="contact sheet of a word: a row per candidate, a column per sample")
    add_request_options(p)
    _add_image_options(p, default_size=256)
    p.add_argument("--workers", type=int, choices=(1, 2), default=1,
                   help="2 = render every second image in a second process (1)")
    p.add_argument("-o", "--out", required=True, metavar="OUT.png")
    p.set_defaults(func=cmd_sheet)


def _add_image_options(p: argparse.ArgumentParser, default_size: int = 512) -> None:
    p.add_argument("--view", choices=("front", "three-quarter"), default="front")
    p.add_argument("--no-wrinkles", dest="wrinkles", action="store_false",
                   help="draw the bare deformed skin, without the folds the FAPs cause (forehead lines, "
                        "the brows' furrow, nasolabial folds, the nose's wrinkle)")
    p.add_argument("--size", type=int, default=default_size, help=f"image side in pixels ({default_size})")
    p.add_argument("--mesh", metavar="DIR", help="a head directory (default: the MakeHuman head)")


# ------------------------------------------------------------------------------------ mesh info
def cmd_mesh_info(args: argparse.Namespace) -> int:
    from ..face.mesh import head_info, load_head
    from ..face.rig import build_rig

    head = load_head(args.mesh)
    info = head_info(head)
    rig = build_rig(head)
    print(f"head: {info['path']}")
    print(f"  {info['vertices']} vertices, {info['triangles']} triangles, eyeballs: "
          f"{', '.join(info['eyeballs']) or 'none'}")
    print(f"  licence: {info['licence']}")
    print("FAPU0 (model units, metres for the default head; FAPU = FAPU0 / 1024):")
    for k, v in info["fapu0"].items():
        print(f"  {k:<13} {v:.6f}  ({v * 1000:.2f} mm)")
    print(f"feature points: {info['feature_points']}; uncertain: {', '.join(info['uncertain_points']) or 'none'}")
    shown = sorted(rig.supported)
    print(f"FAPs shown: {len(shown)} of 66 low-level")
    for fap, why in sorted(rig.unsupported.items()):
        print(f"  not shown: FAP {fap} ({FAPS[fap].name}): {why}")
    if args.points:
        for name, fp in head.points.items():
            where = f"vertex {fp.vertex}" if fp.vertex is not None else f"point on {fp.mesh or 'no mesh'}"
            flag = " [uncertain]" if fp.uncertain else ""
            print(f"  {name:<5} {where:<18} {fp.how}{flag}")
    return 0


# ----------------------------------------------------------------------------------- mesh check
def cmd_mesh_check(args: argparse.Namespace) -> int:
    from ..face.checkrun import run_check, write_limits
    from ..face.limits import measured_limits
    from ..face.mesh import load_head
    from ..face.render import RenderService
    from ..face.rig import build_rig

    head = load_head(args.mesh)
    rig = build_rig(head)
    if args.write_limits:
        print(f"wrote {write_limits(rig)}")
        measured_limits.cache_clear()
    lexicon, library = sources_from_args(args)
    if args.no_render:
        report = run_check(rig, library, lexicon)
    else:
        with RenderService(args.mesh) as svc:
            report = run_check(rig, library, lexicon, svc)
    print(f"mesh check of {head.path}: {report.cases} cases, {report.renders} mask renders")
    _print_per_fap(rig, report)
    listed = report.faults if args.all else {k: v for k, v in report.faults.items() if k in report.failed}
    for label, faults in listed.items():
        mark = "FAIL" if label in report.failed else "    "
        print(f"{mark} {label}: " + "; ".join(f.describe() for f in faults))
    others = len(report.faults) - len(report.failed)
    if report.ok:
        print(f"archetypes: no fault within their ranges ({others} other cases with a fault"
              f"{'' if args.all else '; --all lists them'})")
        return 0
    print(f"archetypes: {len(report.failed)} cases with a fault within their ranges")
    return 1


def _print_per_fap(rig, report) -> None:
    from ..face.limits import measured_limits

    limits = measured_limits(rig.head)
    print("FAP alone (practical range = the FAP table's; shown = the head's measured range, values past it "
          "are drawn at it and warned):")
    for fap in sorted(rig.supported):
        info = FAPS[fap]
        pr = f"{info.practical_range[0]}..{info.practical_range[1]}" if info.practical_range else "-"
        shown = f"{limits[fap][0]}..{limits[fap][1]}" if fap in limits else "all of it"
        worst = report.worst.get(fap)
        clamp = report.clamped.get(fap)
        what = (f"worst: {worst[0]}: {worst[1].describe()}" if worst else
                f"largest drawn as: {clamp[0]} -> {clamp[1]}" if clamp else "no fault")
        print(f"  FAP {fap:>2} {info.name:<22} practical {pr:<15} shows {shown:<15} {what}")


# --------------------------------------------------------------------------------------- values
_INT = re.compile(r"[+-]?[0-9]{1,4000}\Z")
#: The top of a heat map's scale may be set up to a metre (the head is about 25 cm).
MAX_HEAT_MM = 1000.0


def parse_values(text: str, option: str = "--values") -> dict[int, int]:
    """``3:400,open_jaw:200`` -> {3: 400, 3...}; FAPs by number or name, values as plain
    integers (ASCII digits, no ``_``), each FAP once."""
    out: dict[int, int] = {}
    for part in filter(None, (s.strip() for s in text.split(","))):
        key, sep, value = part.partition(":")
        if not sep:
            key, sep, value = part.partition("=")
        if not sep:
            raise FapreviewError(f"{option} takes FAP:VALUE pairs, got {brief(part)}")
        fap = fap_number(key.strip())
        if not _INT.match(value.strip()):
            raise FapreviewError(f"{option}: {brief(value)} is not an integer")
        if fap in out:
            raise FapreviewError(f"{option}: FAP {fap} is given twice")
        out[fap] = int(value)
    return out


def candidate_of(result: Result, which: str) -> Candidate:
    if not result.candidates:
        raise FapreviewError("the result has no candidates")
    for c in result.candidates:
        if c.id == which:
            return c
    if which.isascii() and which.isdigit() and int(which) < len(result.candidates):
        return result.candidates[int(which)]
    ids = ", ".join(c.id for c in result.candidates)
    raise FapreviewError(f"no candidate {brief(which)}: use 0-{len(result.candidates) - 1} or one "
                         f"of {ids}")


def values_of(candidate: Candidate, sample: int) -> dict[int, int]:
    """Sample K (1-based) of a candidate, or with K = 0 the centres of its ranges."""
    if sample == 0:
        return centre_values(candidate.faps)
    if not 1 <= sample <= len(candidate.samples):
        raise FapreviewError(f"candidate {candidate.id} has samples 1-{len(candidate.samples)}, not {sample} "
                             "(use --samples N to draw more, or --sample 0 for the range centres)")
    return dict(candidate.samples[sample - 1].values)


def values_from_args(args: argparse.Namespace
                     ) -> tuple[dict[int, int], str, dict[int, str], Candidate | None]:
    """The values to render, what they are, and FAP -> why for what the source holds that no
    render shows (the high-level FAPs of a .fap file)."""
    sources = [args.term is not None, bool(getattr(args, "ae", None)), bool(args.fap),
               bool(args.json), bool(args.values)]
    if sum(sources) != 1:
        raise FapreviewError("give exactly one of TERM, --ae A,E, --fap FILE, --json FILE, --values F:V,...")
    if args.values:
        return parse_values(args.values), "values", {}, None
    if args.fap:
        seq = read_fap(args.fap, getattr(args, "as_player", "generic"))
        if not 0 <= args.frame < len(seq.frames):
            raise FapreviewError(f"{args.fap} has frames 0-{len(seq.frames) - 1}, not {args.frame}")
        return (dict(seq.frames[args.frame].values), f"{Path(args.fap).name} frame {args.frame}",
                high_level_notes(seq), None)
    if args.json:
        result = jsonio.read_result(args.json)
    else:
        result = result_from_args(args)
    c = candidate_of(result, args.candidate)
    return values_of(c, args.sample), f"candidate {c.id} sample {args.sample}", {}, c


def base_from_args(args: argparse.Namespace, candidate: Candidate | None) -> dict[int, int]:
    """``--base`` of ``render --mode difference``: FAP values, or the range centres of
    ``candidate``, the one rendered (None: the values came from no candidate); refused without
    the difference mode, and that mode without it."""
    base = getattr(args, "base", None)
    if (base is None) != (args.mode != "difference"):
        raise FapreviewError("--mode difference compares the face with --base F:V,... or --base "
                             "centres" if base is None else "--base is used only with --mode difference")
    if base is None:
        return {}
    if base.strip().lower() != "centres":
        return parse_values(base, "--base")
    if candidate is None:
        raise FapreviewError("--base centres needs a candidate: TERM, --ae A,E or --json FILE")
    return values_of(candidate, 0)


def check_image_args(args: argparse.Namespace) -> None:
    """The image options of ``render`` and ``sheet``, checked before anything is generated."""
    from ..face.render import MAX_SIZE

    if not 16 <= args.size <= MAX_SIZE:
        raise FapreviewError(f"--size {args.size}: an image is 16-{MAX_SIZE} pixels wide")
    heat = getattr(args, "heat_max", None)
    if heat is not None:
        if not (math.isfinite(heat) and 0 < heat <= MAX_HEAT_MM):
            raise FapreviewError(f"--heat-max takes millimetres, more than 0 and at most "
                                 f"{MAX_HEAT_MM:g}, got {heat:g}")
        if args.mode not in ("heatmap", "difference"):
            print("fapreview: warning: --heat-max is used only with --mode heatmap or difference",
                  file=sys.stderr)


def report(unsupported: Mapping[int, str], problems, stream=None) -> None:
    stream = stream or sys.stderr
    for fap, why in sorted(unsupported.items()):
        print(f"fapreview: not shown: FAP {fap} ({FAPS[fap].name}): {why}", file=stream)
    for msg in problems:
        print(f"fapreview: warning: {msg}", file=stream)


# ------------------------------------------------------------------------------ render / sheet
def cmd_render(args: argparse.Namespace) -> int:
    from ..core.values import check_values
    from ..face.render import RenderRequest, RenderService

    check_image_args(args)
    values, what, hidden, candidate = values_from_args(args)
    values = _as_player(args.as_player, values)
    check_values(values)  # a value beyond its bound fails before the renderer starts
    base = base_from_args(args, candidate)
    req = RenderRequest.of(values, view=args.view, size=args.size, mode=args.mode, mesh_dir=args.mesh,
                           heat_max_mm=args.heat_max, wrinkles=args.wrinkles,
                           base_values=tuple(base.items()))
    if args.animated:
        return _render_clip(args, req, what, hidden)
    with RenderService(args.mesh) as svc:
        result = svc.render(req)
    report({**hidden, **result.unsupported}, result.warnings)
    result.save(args.out)
    print(f"wrote {args.out} ({what}, {len(req.values)} FAPs, {args.mode}, {args.view}, {args.size} px)")
    return 0


def _as_player(player: str, values: Mapping[int, float]) -> dict[int, int]:
    """The values as ``player`` shows them (``render --as-player``), each FAP that player fills
    named on stderr: the expert sees what the player will show, and why it differs."""
    from ..core.players import filled_by_xface, shown_by

    shown = shown_by(player, values)  # type: ignore[arg-type]
    if player == "xface":
        for fap, partner in filled_by_xface(values).items():
            print(f"fapreview: as Xface shows it: FAP {fap} ({FAPS[fap].name}) = {shown[fap]}, "
                  f"from FAP {partner}", file=sys.stderr)
    return shown


def _render_clip(args: argparse.Namespace, req, what: str, hidden: Mapping[int, str]) -> int:
    """``render --animate``: every frame of the expression's animation, as a clip."""
    from ..core.animation import Timing
    from ..face.clip import clip_kind, render_clip, write_clip
    from ..face.render import RenderService

    timing = Timing(args.fps, args.onset, args.apex, args.offset)
    kind = clip_kind(args.out)  # a wrong suffix fails before anything is rendered
    with RenderService(args.mesh) as svc:
        report(hidden, ())
        clip = render_clip(svc, req, timing)
        apex = svc.render(req)
    report(apex.unsupported, apex.warnings)
    out = write_clip(clip, args.out)
    print(f"wrote {out} ({what}: {kind}, {len(clip.frames)} frames at {timing.fps} fps, apex at "
          f"frame {timing.apex_frame + 1}, {args.mode}, {args.view}, {args.size} px)")
    return 0


def cmd_sheet(args: argparse.Namespace) -> int:
    from PIL import Image

    from ..core.values import check_values
    from ..face.mesh import load_head
    from ..face.quality import value_warnings
    from ..face.render import RenderService
    from ..face.rig import build_rig, unsupported_faps
    from ..face.sheet import AheadWorker, SheetRow, contact_sheet

    check_image_args(args)
    result = result_from_args(args)
    rows = [SheetRow(c.id, tuple(dict(s.values) for s in c.samples)) for c in result.candidates]
    if not any(r.samples for r in rows):
        raise FapreviewError("no samples to show: use --samples N with N >= 1")
    head = load_head(args.mesh)
    missing: dict[int, str] = {}
    problems: list[str] = []
    rig = build_rig(head)
    for r in rows:
        for s in r.samples:
            missing.update(unsupported_faps(s, head))
            found = check_values(s) + value_warnings(rig, s)
            problems.extend(f"{r.label}: {p}" for p in found if f"{r.label}: {p}" not in problems)
    report(missing, problems)
    title = f"{args.term or args.ae}: {len(rows)} candidates x {max(len(r.samples) for r in rows)} samples"
    with RenderService(args.mesh) as svc:
        if args.workers == 2:
            with AheadWorker(args.mesh) as ahead:
                image = contact_sheet(svc, rows, title=title, size=args.size, view=args.view,
                                      mesh_dir=args.mesh, ahead=ahead, wrinkles=args.wrinkles)
        else:
            image = contact_sheet(svc, rows, title=title, size=args.size, view=args.view, mesh_dir=args.mesh,
                                  wrinkles=args.wrinkles)
    Image.fromarray(image).save(args.out)
    print(f"wrote {args.out} ({title})")
    return 0
