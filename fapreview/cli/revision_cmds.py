"""Corrections from the command line: ``review correct`` (a revision of a candidate or of the
sample on screen), ``review lineage``, and ``archetypes correct`` / ``archetypes export`` (the
archetype library's profiles corrected in the store, and the library file they make).

The words (:func:`.correction_words.parse_correction`: ``--set FAP=LO:HI``, ``--value FAP=V``,
``--drop FAP``, ``-m REASON``) make the core's :class:`~fapreview.core.correction.Correction`, so
the command line refuses exactly what the app's editor refuses, with the same message and the
flags that answer it; the store does the rest in one transaction.
"""

from __future__ import annotations

import argparse

from ..core.correction import Correction
from ..core.errors import FapreviewError
from ..core.library import load_library
from ..core.revision import with_profiles
from ..core.sampling import DEFAULT_SIGMA_DIVISOR
from ..review.profile_revisions import library_text, write_library
from ..review.records import LineageRow
from .common import add_source_options
from .correction_words import parse_correction
from .db_cmds import open_store, reviewer


def _correction_options(p: argparse.ArgumentParser, sample: bool) -> None:
    p.add_argument("--set", action="append", default=[], metavar="FAP=LO:HI",
                   help="set or add a FAP's range (a number or a name: open_jaw=100:300); repeatable")
    if sample:
        p.add_argument("--value", action="append", default=[], metavar="FAP=V",
                       help="edit the value of the sample corrected (ID 12/1); repeatable")
    p.add_argument("--drop", action="append", default=[], metavar="FAP", help="drop a FAP; repeatable")
    p.add_argument("-m", "--reason", metavar="REASON", help="why it changes (required)")


def register_review(rsub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """``review correct`` and ``review lineage``."""
    p = rsub.add_parser("correct", parents=[common],
                        help="store a correction as a revision: a new candidate with fresh samples")
    p.add_argument("id", metavar="ID", help="a candidate (12) or the sample whose values you edit (12/1)")
    _correction_options(p, sample=True)
    p.add_argument("--samples", type=int, default=4, metavar="N",
                   help="fresh Gaussian samples of the corrected ranges (4), after the edited sample")
    p.add_argument("--seed", type=int, metavar="S", help="seed of the samples (default: drawn, and recorded)")
    p.add_argument("--sigma-divisor", type=float, default=DEFAULT_SIGMA_DIVISOR, metavar="D",
                   help="sigma = range length / D (6)")
    p.set_defaults(func=cmd_correct)
    p = rsub.add_parser("lineage", parents=[common],
                        help="where a candidate comes from: the rules' candidate, then each revision")
    p.add_argument("id", metavar="ID", help="a candidate id (12)")
    p.set_defaults(func=cmd_lineage)


def register_archetypes(sub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """``archetypes correct`` and ``archetypes export`` under the core's ``archetypes``, which
    lists the library when no action is given."""
    parent = sub.choices["archetypes"]
    asub = parent.add_subparsers(dest="archetypes_command", metavar="ACTION")
    p = asub.add_parser("correct", parents=[common],
                        help="store a corrected profile of the library (sadness-0 -> sadness-0.rN)")
    p.add_argument("profile", metavar="PROFILE_ID", help="a profile of the library, e.g. sadness-0")
    _correction_options(p, sample=False)
    add_source_options(p)
    p.set_defaults(func=cmd_archetypes_correct)
    p = asub.add_parser("export", parents=[common],
                        help="write the store's corrected profiles as a library file (--library, "
                             "--add-library)")
    p.add_argument("-o", "--out", required=True, metavar="FILE", help="the library file to write")
    p.set_defaults(func=cmd_archetypes_export)


def _correction(args: argparse.Namespace) -> Correction:
    return parse_correction(args.reason or "", args.set, getattr(args, "value", []), args.drop)


def cmd_correct(args: argparse.Namespace) -> int:
    correction = _correction(args)  # the core's checks, before the database is opened
    with open_store(args) as store:
        row = store.add_revision(reviewer(args, store), args.id, correction, samples=args.samples,
                                 seed=args.seed, sigma_divisor=args.sigma_divisor)
        step = store.lineage(row.id)[-1]
    print(f"revision stored as candidate {row.id} ({row.label} · {row.key}): a revision of "
          f"candidate {step.parent_id} by {step.reviewer}, {row.n_samples} samples (seed "
          f"{step.seed}, sigma divisor {step.sigma_divisor:g})")
    print("\n".join(f"  {change}" for change in step.changes))
    return 0


def lineage_lines(chain: list[LineageRow]) -> list[str]:
    """A lineage in words, root first; nothing for the rules' own candidate."""
    if len(chain) < 2:
        return []
    root = chain[0]
    lines = [f"lineage: candidate {root.candidate_id} ({root.key}) from the rules, {root.created}"]
    for n, step in enumerate(chain[1:], 1):
        where = f" on sample {step.on_sample}" if step.on_sample is not None else ""
        lines.append(f"  revision {n}: candidate {step.candidate_id} ({step.key}) from "
                     f"{step.parent_id}{where} by {step.reviewer} at {step.created}: {step.reason!r}"
                     f"; samples from seed {step.seed}, sigma divisor {step.sigma_divisor:g}")
        lines += [f"    {change}" for change in step.changes]
    return lines


def cmd_lineage(args: argparse.Namespace) -> int:
    with open_store(args, readonly=True) as store:
        chain = store.lineage(args.id)
    print("\n".join(lineage_lines(chain)) if len(chain) > 1 else
          f"candidate {chain[0].candidate_id} ({chain[0].key}) is the rules' own, from "
          f"{chain[0].created}: it has no revision above it")
    return 0


def cmd_archetypes_correct(args: argparse.Namespace) -> int:
    correction = _correction(args)
    with open_store(args) as store:
        library = with_profiles(load_library(args.library, args.add_library),
                                [r.profile for r in store.corrected_profiles()], store.location)
        parent = next((p for p in library.all_profiles() if p.name == args.profile), None)
        if parent is None:
            names = [p.name for p in library.all_profiles()]
            shown = ", ".join(names[:8]) + (", ..." if len(names) > 8 else "")
            raise FapreviewError(f"the library ({library.origin}) has no profile {args.profile!r}; "
                                 f"it holds {shown}")
        row = store.correct_archetype(reviewer(args, store), parent, correction)
    print(row.name)
    print(f"  {row.profile.provenance['source']}")
    print("\n".join(f"  {change}" for change in row.changes))
    return 0


def cmd_archetypes_export(args: argparse.Namespace) -> int:
    with open_store(args, readonly=True) as store:
        rows = store.corrected_profiles()
        text = library_text(rows, store.db.schema_version)
    out = write_library(text, args.out)
    print(f"wrote {out}: {len(rows)} corrected profile(s) ({', '.join(r.name for r in rows)}); "
          f"load with --add-library {out}")
    return 0
