"""Options shared by sub-commands (what to generate, from which lexicon and library), so that
``generate``, ``render``, ``sheet`` and ``review add`` read a request the same way."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from ..core.errors import FapreviewError
from ..core.generate import ACTIVATIONS, ANGLES, WEIGHTS, Options, Request, Result, generate
from ..core.lexicon import Lexicon, load_lexicon
from ..core.library import Library, load_library
from ..core.players import PLAYERS, TARGETS
from ..core.ruleset import RuleSet, load_rule_set
from ..core.values import range_warnings

#: The flags that give each remedy a core error names (``FapreviewError.remedies``): the core's
#: messages name no flag, since the app shows them too.
REMEDY_FLAGS = {
    "activation=shifted": "--activation shifted", "angle=atan2": "--angle atan2",
    "pair": "--pair A1,A2", "clamp": "--clamp", "samples": "--samples N", "fps=25": "--fps 25",
    "player=generic": "--player generic", "player=xface": "--player xface", "seed": "--seed N",
    "reason": "-m REASON", "range": "--set FAP=LO:HI", "value": "--value FAP=V",
    "a sample": "a target such as 12/1",
}


def message_with_flags(err: FapreviewError) -> str:
    """The error's one-line message, with the flags of the remedies it names, if any."""
    flags = [REMEDY_FLAGS[r] for r in err.remedies if r in REMEDY_FLAGS]
    return f"{err} ({' or '.join(flags)})" if flags else str(err)


def add_player_option(p: argparse.ArgumentParser) -> None:
    """``--player``: the target the `.fap` files are written for."""
    p.add_argument("--player", choices=PLAYERS, default="generic",
                   help="the player the .fap files are for: "
                        + "; ".join(f"{name}: {what}" for name, what in TARGETS.items())
                        + " (generic)")


def add_source_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--lexicon", metavar="FILE", help="a lexicon file that adds or overrides words")
    p.add_argument("--library", metavar="FILE", help="an archetype profile library to use instead")
    p.add_argument("--add-library", metavar="FILE", action="append", default=[],
                   help="add the profiles of FILE (e.g. an export's profiles.json) to the library; "
                        "repeatable")


def add_request_options(p: argparse.ArgumentParser, term_required: bool = False) -> None:
    """TERM | --ae A,E, the pair and every rule and sampling option."""
    p.add_argument("term", nargs=None if term_required else "?", metavar="TERM",
                   help="an emotion word from the lexicon")
    if not term_required:
        p.add_argument("--ae", metavar="A,E", help="a point: activation,evaluation (e.g. -0.3,-2.5)")
    p.add_argument("--pair", metavar="A1,A2", help="the two emotions to combine (overrides the lexicon)")
    p.add_argument("--samples", type=int, default=4, help="Gaussian samples per candidate (4)")
    p.add_argument("--seed", type=int, default=0, help="seed of the samples (0)")
    p.add_argument("--weights", choices=WEIGHTS, default="proximity",
                   help="arc weights: proximity (default) or as-printed (the paper's formula)")
    p.add_argument("--activation", choices=ACTIVATIONS, default="shifted",
                   help="activation scale for the ratios: shifted (a+4, default), signed, magnitude")
    p.add_argument("--angle", choices=ANGLES, default="atan2",
                   help="wheel angle: atan2 (default) or atan (the paper's tan^-1(a/e))")
    p.add_argument("--length-factor", type=float, default=1.0,
                   help="rule 2 length factor (1; the paper's garbled '1/3' is 0.3333)")
    p.add_argument("--sigma-divisor", type=float, default=6.0,
                   help="sigma = range length / divisor (6)")
    p.add_argument("--clamp", action="store_true",
                   help="clamp t to [0, 1] when the pair's arc does not hold the point")
    p.add_argument("--literal", action="store_true",
                   help="the paper's printed formulas: atan, as-printed weights, signed, 1/3")
    add_rules_option(p)
    add_source_options(p)


def add_rules_option(p: argparse.ArgumentParser) -> None:
    """``--rules``: the rule set to generate with (docs/rules.md)."""
    p.add_argument("--rules", metavar="FILE|NAME",
                   help="a rule set: default, literal, a rule set file (rules fit -o), or with "
                        "review add a set the review keeps (rules list)")


def add_animation_options(p: argparse.ArgumentParser) -> None:
    """How `.fap` files are written: one frame, or an onset-apex-offset animation."""
    p.add_argument("--animated", action="store_true",
                   help="onset-apex-offset sequences instead of single frames")
    p.add_argument("--fps", type=int, default=25, help="frames per second of the .fap files (25)")
    p.add_argument("--onset", type=float, default=0.5, help="animated: seconds up to the apex (0.5)")
    p.add_argument("--apex", type=float, default=1.0, help="animated: seconds held (1.0)")
    p.add_argument("--offset", type=float, default=0.5, help="animated: seconds back to neutral (0.5)")


def _floats(text: str, what: str, n: int = 2) -> tuple[float, ...]:
    parts = [s.strip() for s in text.split(",")]
    if len(parts) != n:
        raise FapreviewError(f"{what} takes {n} numbers separated by a comma, got {text!r}")
    try:
        values = tuple(float(s) for s in parts)
    except ValueError:
        raise FapreviewError(f"{what} takes numbers, got {text!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise FapreviewError(f"{what} takes finite numbers, got {text!r}")
    return values


def options_from_args(args: argparse.Namespace, rules: RuleSet | None = None) -> Options:
    """The options the arguments give; ``rules``: the set ``--rules`` named, when the caller
    found it (in a review), else it is a built-in set or a file."""
    values: dict[str, Any] = dict(samples=args.samples, seed=args.seed,
                                  sigma_divisor=args.sigma_divisor, clamp=args.clamp)
    if rules is None and getattr(args, "rules", None):
        rules = load_rule_set(args.rules)
    if rules is not None:
        if args.literal:
            raise FapreviewError("--rules and --literal both name the rules; give one")
        values["rules"] = rules
    if args.literal:
        return Options.literal(**values)
    return Options(weights=args.weights, activation=args.activation, angle=args.angle,
                   length_factor=args.length_factor, **values)


def request_from_args(args: argparse.Namespace, rules: RuleSet | None = None) -> Request:
    ae = getattr(args, "ae", None)
    if (args.term is None) == (ae is None):
        raise FapreviewError("give either a word (TERM) or a point (--ae A,E), not both or neither")
    pair = None
    if args.pair:
        parts = tuple(s.strip().lower() for s in args.pair.split(","))
        if len(parts) != 2 or not all(parts):
            raise FapreviewError(f"--pair takes two emotions separated by a comma, got {args.pair!r}")
        pair = (parts[0], parts[1])
    options = options_from_args(args, rules)
    if ae is not None:
        a, e = _floats(ae, "--ae")
        return Request(None, a, e, pair, options)
    return Request(args.term, None, None, pair, options)


def sources_from_args(args: argparse.Namespace) -> tuple[Lexicon, Library]:
    return (load_lexicon(getattr(args, "lexicon", None)),
            load_library(getattr(args, "library", None), getattr(args, "add_library", None) or ()))


def result_from_args(args: argparse.Namespace, rules: RuleSet | None = None) -> Result:
    """Generate what the arguments ask for (``rules``: as for :func:`options_from_args`)."""
    lexicon, library = sources_from_args(args)
    return generate(request_from_args(args, rules), lexicon, library)


def print_range_warnings(result: Result) -> None:
    """On stderr, each candidate's ranges far outside their FAP's practical range: legal, but the
    face will look broken (``generate`` and ``review add`` alike)."""
    for c in result.candidates:
        for warning in range_warnings(c.faps):
            print(f"fapreview: warning: candidate {c.id}: {warning}", file=sys.stderr)
