"""Sub-commands over the core: generate, lexicon, archetypes, fap validate, reproduce."""

from __future__ import annotations

import argparse
import os
import secrets
import shutil
import sys
from pathlib import Path

from ..core import jsonio
from ..core.animation import Timing
from ..core.datafile import dumps
from ..core.errors import FapreviewError
from ..core.fapfile import fap_warnings, format_expression, read_fap, write_text_atomic
from ..core.faps import FAPS
from ..core.generate import Candidate, Result
from ..core.lexicon import load_lexicon
from ..core.library import load_library
from ..core.names import ascii_token, sample_stem
from ..core.players import PLAYERS, filled_by_xface
from ..core.reproduce import table2_report
from ..core.ruleset import load_rule_set
from . import engine_cmds
from .common import (add_animation_options, add_player_option, add_request_options,
                     add_rules_option, add_source_options, print_range_warnings, result_from_args,
                     sources_from_args)


def register(sub: argparse._SubParsersAction) -> None:
    """Add the core's sub-commands to the ``fapreview`` parser."""
    p = sub.add_parser("generate", help="candidate profiles for a word or a wheel point")
    add_request_options(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("-o", "--out", metavar="DIR", help="write one JSON file and one .fap per sample")
    add_animation_options(p)
    add_player_option(p)
    p.set_defaults(func=cmd_generate)

    p = sub.add_parser("lexicon", help="list the words loaded (provisional ones marked)")
    add_source_options(p)
    p.set_defaults(func=cmd_lexicon)

    p = sub.add_parser("archetypes", help="list the archetype profiles loaded, with provenance")
    add_source_options(p)
    p.set_defaults(func=cmd_archetypes)

    p = sub.add_parser("fap", help=".fap files")
    fsub = p.add_subparsers(dest="fap_command", metavar="ACTION", required=True)
    v = fsub.add_parser("validate", help="say whether a .fap file is valid and what it holds")
    v.add_argument("file", metavar="FILE")
    v.add_argument("--player", choices=PLAYERS, default="generic",
                   help="read it as this player does: xface also reads decimals, and says which "
                        "lip FAPs Xface fills from their partners (generic)")
    v.set_defaults(func=cmd_fap_validate)
    engine_cmds.register_fap(fsub)  # fap convert: into the engines' formats

    p = sub.add_parser("reproduce", help="compare with the paper")
    rsub = p.add_subparsers(dest="what", metavar="WHAT", required=True)
    t = rsub.add_parser("table2", help="depressed beside the paper's Table 2")
    add_source_options(t)
    add_rules_option(t)
    t.set_defaults(func=cmd_table2)


def candidate_table(c: Candidate) -> str:
    sources = " + ".join(f"{a} P({k})" for a, k in zip(c.pair, c.profiles, strict=False))
    head = f"candidate {c.id}: {sources}, {len(c.faps)} FAPs"
    cols = f"{'FAP':>4} {'name':<22} {'rule':<13} {'range':>14}"
    cols += "".join(f" {'s' + str(i + 1):>6}" for i in range(len(c.samples)))
    rows = [head, cols]
    for fap in sorted(c.trace):
        entry = c.trace[fap]
        rng = "dropped" if entry.result is None else f"[{entry.result[0]}, {entry.result[1]}]"
        row = f"{fap:>4} {FAPS[fap].name:<22} {entry.rule:<13} {rng:>14}"
        row += "".join(f" {s.values.get(fap, ''):>6}" for s in c.samples)
        if entry.notes:
            row += "   " + "; ".join(entry.notes)
        rows.append(row)
    return "\n".join(rows)


def context_line(result: Result) -> str:
    ctx = result.context
    point = f"({ctx['activation']:g}, {ctx['evaluation']:g})"
    rules = result.request.options.rules  # a set the options do not express: named
    made_with = "" if rules is None else f"; rule set {rules.label}" + (
        f", {ctx['rules']['override']}'s own parameters" if ctx.get("rules", {}).get("override")
        else "")
    if ctx.get("mode") == "same category":
        return (f"{result.request.label.token} {point}: same category as {ctx['category']} "
                f"(anchor {ctx['anchor']}), r = {ctx['r']:.3f}{made_with}")
    return (f"{result.request.label.token} {point} at {ctx['omega']:.1f} deg: {ctx['pair'][0]} "
            f"({ctx['omega1']:.1f} deg) + {ctx['pair'][1]} ({ctx['omega2']:.1f} deg), "
            f"{ctx['pair_reason']}; t = {ctx['t']:.3f}, w = ({ctx['w1']:.3f}, {ctx['w2']:.3f}), "
            f"r = ({ctx['r1']:.3f}, {ctx['r2']:.3f}){made_with}")


def output_files(result: Result, args: argparse.Namespace) -> dict[str, str]:
    """Name -> text of every file ``generate -o`` writes: one JSON file for the whole result and
    one .fap per sample (static, or animated, for ``--player``), named by what it holds
    (``depressed_fear0+sadness0_sample1.fap``: samples counted from 1, ASCII for any word). All
    are made, and so checked, before any is written; the timing is checked even for static
    files, which use its frame rate only."""
    Timing(args.fps, args.onset, args.apex, args.offset)
    label = result.request.label.token
    files = {f"{ascii_token(label)}.json": dumps(jsonio.result_to_dict(result))}
    for c in result.candidates:
        for k, s in enumerate(c.samples):
            stem = sample_stem(label, c.id, k + 1)
            files[f"{stem}.fap"] = format_expression(
                stem, s.values, args.animated, args.fps, args.onset, args.apex, args.offset,
                args.player)
    return files


def _write_into(folder: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        write_text_atomic(folder / name, text, "utf-8" if name.endswith(".json") else "ascii")


def write_outputs(files: dict[str, str], out: Path) -> None:
    """Into an existing folder, file by file (each atomically); a new folder (and any missing
    parent) is made whole in a hidden sibling and renamed into place, or not at all."""
    if out.is_dir():
        _write_into(out, files)
        return
    if out.exists() or out.is_symlink():
        raise FapreviewError(f"{out}: exists and is not a folder")
    target = Path(os.path.abspath(out))
    top = target  # the outermost folder that does not exist yet
    while not top.parent.exists():
        top = top.parent
    tmp = top.parent / f".{top.name}.new-{secrets.token_hex(4)}"
    try:
        inner = tmp / target.relative_to(top)
        inner.mkdir(parents=True)
        _write_into(inner, files)
        os.rename(tmp, top)
    except OSError as err:
        raise FapreviewError(f"{out}: cannot write the files ({err.strerror or err}); nothing "
                             "was written") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def cmd_generate(args: argparse.Namespace) -> int:
    result = result_from_args(args)
    files = output_files(result, args) if args.out else {}
    print_range_warnings(result)
    if args.json:
        print(dumps(jsonio.result_to_dict(result)), end="")
    else:
        print(context_line(result))
        for note in result.context.get("notes", []):
            print(f"note: {note}")
        for c in result.candidates:
            print()
            print(candidate_table(c))
    if args.out:
        write_outputs(files, Path(args.out))
        print(f"wrote {len(files)} files to {args.out}", flush=True)
    return 0


def cmd_lexicon(args: argparse.Namespace) -> int:
    lexicon = load_lexicon(args.lexicon)
    print(f"{'word':<12} {'a':>5} {'e':>5}  {'role':<26} source")
    for term in sorted(lexicon):
        e = lexicon[term]
        role = (f"anchor of {e.anchor_of}" if e.anchor_of else
                f"category {e.category}" if e.category else
                f"pair {e.pair[0]}+{e.pair[1]}" if e.pair else "")
        mark = "  PROVISIONAL: " + (e.reason or "") if e.provisional else ""
        print(f"{term:<12} {e.activation:>5.1f} {e.evaluation:>5.1f}  {role:<26} {e.source}{mark}")
    return 0


def cmd_archetypes(args: argparse.Namespace) -> int:
    library = load_library(args.library, args.add_library)
    print(f"library: {library.origin} (sha256 {library.digest[:12]})")
    for archetype in library:
        for p in library[archetype]:
            prov = p.provenance
            kind = prov.get("kind", "?")
            how = prov.get("combination") or prov.get("source")
            au_text = _action_units(prov.get("action_units"))
            print(f"{p.name:<12} {kind!s:<10} {len(p):>3} FAPs  {how}" + (f"  [{au_text}]" if au_text else ""))
            faps = ", ".join(f"{k}:[{lo},{hi}]" for k, (lo, hi) in p.faps.items())
            print(f"{'':<12} {faps}")
    return 0


def _action_units(aus: object) -> str:
    """``AU1(1) + AU4(0.8)`` from a provenance's action units, when they are AU -> intensity."""
    if not isinstance(aus, dict):
        return ""
    return " + ".join(f"{au}({v:g})" if isinstance(v, (int, float)) else f"{au}({v})"
                      for au, v in aus.items())


def cmd_fap_validate(args: argparse.Namespace) -> int:
    seq = read_fap(args.file, args.player)
    for warning in fap_warnings(seq):
        print(f"fapreview: warning: {warning}", file=sys.stderr)
    used = sorted({n for fr in seq.frames for n, on in enumerate(fr.mask, start=1) if on})
    print(f"{args.file}: valid .fap (version {seq.version}, name {seq.name}, {seq.fps:g} fps, "
          f"{len(seq.frames)} frame{'s' if len(seq.frames) != 1 else ''}, {seq.seconds:g} s)")
    print(f"FAPs used: {', '.join(f'{n} {FAPS[n].name}' for n in used) or 'none'}")
    if args.player == "xface":
        filled = {f: p for fr in seq.frames for f, p in filled_by_xface(fr.values).items()}
        print("Xface fills: " + (", ".join(f"FAP {f} from FAP {p}" for f, p in sorted(filled.items()))
                                 or "nothing (every lip partner is written)"))
    if len(seq.frames) == 1:
        values = seq.frames[0].values
        print("values: " + " ".join(f"{k}={v}" for k, v in values.items()))
    else:
        peak = {n: max((abs(fr.values.get(n, 0)) for fr in seq.frames)) for n in used if n > 2}
        print("peak |value|: " + " ".join(f"{k}={v}" for k, v in peak.items()))
    return 0


def cmd_table2(args: argparse.Namespace) -> int:
    rules = load_rule_set(args.rules) if args.rules else None
    text, _ = table2_report(*sources_from_args(args), rules)
    print(text)
    return 0
