"""``fapreview rules ...``: rule sets (docs/rules.md). ``fit`` estimates a set from what the panel
of a review corrected and approved, ``show`` prints one, ``compare`` sets two side by side (and
their residuals per FAP on the review's approved profiles, as a table and a PNG), ``list`` and
``add`` the sets a review keeps for the panel's request forms.

A set is named by a file, a built-in name (``default``, ``literal``) or, where a review is open,
the name it is kept under there.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from ..core.datafile import read_text
from ..core.errors import FapreviewError
from ..core.fapfile import write_bytes_atomic, write_text_atomic
from ..core.fit import Estimate
from ..core.fit_errors import Error, pooled
from ..core.fit_run import Fit, score
from ..core.ruleset import BUILT_IN, BY_NAME, DEFAULT, NAMES, RuleSet, RuleSetError, \
    load_rule_set, parse_rule_set
from ..review.db import default_target
from ..review.engine.location import is_url
from ..review.errors import StoreError
from ..review.policy import POLICY_HELP
from ..review.rule_fit import Collected, collect, fit_store
from ..review.rule_plots import residuals_png
from ..review.store import Store
from .db_cmds import open_store, reviewer

#: The request options a rule set stands for (``review show`` names the set instead).
RULE_OPTIONS = ("weights", "activation", "angle", "length_factor")
#: How many rows of each error table the report prints (the worst first).
SHOWN = 15


def in_review(spec: str | None) -> bool:
    """Whether ``--rules SPEC`` names a set a review keeps (not built in, not a file)."""
    return spec is not None and spec not in BUILT_IN and not Path(spec).exists()


def stored_rules(store: Store, spec: str | None) -> RuleSet | None:
    """The set ``spec`` names in ``store``, when it names one there (else None: the caller loads
    a built-in set or a file)."""
    return store.rule_set(spec).rule_set if spec is not None and in_review(spec) else None


def _resolved(spec: str, args: argparse.Namespace) -> RuleSet:
    """A built-in set, a file, or a set the review keeps (the review opened to read only)."""
    if not in_review(spec):
        return load_rule_set(spec)
    try:
        store = open_store(args, readonly=True)
    except StoreError as err:
        raise RuleSetError(f"there is no rule set called {spec!r}: no such file, not one of "
                           f"{', '.join(BUILT_IN)}, and no review to look in ({err})") from None
    with store:
        return store.rule_set(spec).rule_set


def register(sub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add ``rules`` (``common``: the store options every review command takes)."""
    rules = sub.add_parser("rules", help="rule sets: fit them to the panel, show, compare, keep")
    rsub = rules.add_subparsers(dest="rules_command", metavar="ACTION", required=True)
    p = rsub.add_parser("fit", parents=[common],
                        help="estimate a rule set from the corrected and approved profiles")
    p.add_argument("--name", default="fitted", help="the new set's name (fitted)")
    p.add_argument("-o", "--out", metavar="FILE", help="write the set to FILE (JSON)")
    p.add_argument("--keep", action="store_true",
                   help="keep the set in the review, for every request form (the lead)")
    p.add_argument("--per-pair", action="store_true",
                   help="also fit each pair of archetypes (and each category) on its own")
    p.add_argument("--no-held-out", dest="held_out", action="store_false",
                   help="skip the leave-one-request-out error (one refit per request)")
    p.add_argument("--policy", default="majority", metavar="POLICY", help=POLICY_HELP)
    p.set_defaults(func=cmd_fit)
    p = rsub.add_parser("show", parents=[common], help="a rule set's parameters and provenance")
    p.add_argument("set", metavar="FILE|NAME")
    p.set_defaults(func=cmd_show)
    p = rsub.add_parser("compare", parents=[common],
                        help="two rule sets side by side, scored on the review's approved profiles")
    p.add_argument("first", metavar="A")
    p.add_argument("second", metavar="B")
    p.add_argument("--png", metavar="FILE", help="write the residuals per FAP as a PNG")
    p.add_argument("--policy", default="majority", metavar="POLICY", help=POLICY_HELP)
    p.set_defaults(func=cmd_compare)
    p = rsub.add_parser("list", parents=[common], help="the rule sets the review keeps")
    p.set_defaults(func=cmd_list)
    p = rsub.add_parser("add", parents=[common], help="keep a rule set file in the review (the lead)")
    p.add_argument("file", metavar="FILE")
    p.set_defaults(func=cmd_add)


# ----------------------------------------------------------------------------------------- fit


def _check_out(path: Path) -> None:
    """Replace only a rule set file: anything else at ``-o`` stays as it is."""
    if not path.exists():
        return
    try:
        parse_rule_set(read_text(path, "rule set file", RuleSetError), str(path))
    except FapreviewError:
        raise FapreviewError(f"{path} exists and is not a rule set file; choose another -o") \
            from None


def cmd_fit(args: argparse.Namespace) -> int:
    out = Path(args.out) if args.out else None
    if out is not None:
        _check_out(out)
    with open_store(args, readonly=not args.keep) as store:
        fit, found = fit_store(store, args.name, args.policy, args.per_pair, args.held_out)
        kept = store.add_rule_set(fit.rule_set, reviewer(args)) if args.keep else None
        where = store.location
    print("\n".join(fit_report(fit, found, where)))
    if out is not None:
        write_text_atomic(out, fit.rule_set.text(), "utf-8")
        print(f"wrote {out}: rule set {fit.rule_set.label}")
    if kept is not None:
        print(f"kept in {where} as rule set #{kept.id} {fit.rule_set.label}")
    return 0


def _estimate_rows(estimates: Sequence[Estimate]) -> list[str]:
    rows = [f"  {'parameter':<17} {'default':>9} {'fitted':>9} {'moved':>9} {'spread':>8}  status"]
    for e in estimates:
        rows.append(f"  {e.name:<17} {e.start:>9.4g} {e.value:>9.5g} {e.moved:>+9.4g} "
                    f"{e.spread:>8.2g}  {e.status}" + (f": {e.why}" if e.why else ""))
    return rows


def _error_rows(title: str, errors: Sequence[Error]) -> list[str]:
    if not errors:
        return []
    worst = sorted(errors, key=lambda e: -e.fitted)[:SHOWN]
    rows = [title, f"  {'':<40} {'bounds':>6} {'fitted':>8} {'default':>8}"]
    rows += [f"  {e.label[:40]:<40} {e.bounds:>6} {e.fitted:>8.1f} {e.default:>8.1f}" for e in worst]
    if len(errors) > len(worst):
        rows.append(f"  ... and {len(errors) - len(worst)} more")
    total = pooled(errors)
    if total is not None:
        closer = 100.0 * (1.0 - total.fitted / total.default) if total.default else 0.0
        rows.append(f"  {'all':<40} {total.bounds:>6} {total.fitted:>8.1f} {total.default:>8.1f}"
                    f"  ({closer:.0f} % closer than the default rules)")
    return rows


def fit_report(fit: Fit, found: Collected, where: str) -> list[str]:
    """What ``rules fit`` prints: the parameters, what is unconstrained and why, the errors per
    profile, per FAP and per request left out, and the ids the fit used and skipped."""
    examples = fit.examples
    lines = [f"rules fit: {len(examples)} approved profiles of "
             f"{len({e.request_id for e in examples})} requests in {where} "
             f"({found.approved} approved, {len(found.skipped)} skipped); noise "
             f"{fit.noise:.1f} FAP units per bound", *_estimate_rows(fit.estimates)]
    loose = [e for e in fit.estimates if not e.constrained]
    if loose:
        lines.append("unconstrained (kept near the default; the data do not fix it alone): "
                     + "; ".join(f"{e.name} ({e.why})" for e in loose))
    for key in fit.pairs:
        own = fit.rule_set.pairs.get(key, {})
        lines.append(f"pair {key}: " + (", ".join(f"{k} = {v:.5g}" for k, v in own.items())
                                        or "no parameter of its own"))
    lines += [f"contradictory, left out: {why}" for why in fit.contradictory]
    lines += _error_rows("error per profile (mean absolute bound difference, FAP units):",
                         fit.per_profile)
    lines += _error_rows("error per FAP:", fit.per_fap)
    lines += _error_rows(f"left out in turn (each request predicted by the fit to the others, "
                         f"{fit.held_out_by}):", fit.held_out) or ["left out in turn: needs approved profiles of two "
                                           "requests or more"]
    revisions = sorted(e.revision_id for e in examples if e.revision_id is not None)
    verdicts = sorted({v for e in examples for v in e.verdict_ids})
    lines.append("used: candidates " + _ids(sorted(e.candidate_id for e in examples))
                 + "; revisions " + (_ids(revisions, "#") or "none")
                 + "; verdicts " + (_ids(verdicts, "#") or "none"))
    lines += [f"skipped: {why}" for why in found.skipped]
    return lines


def _ids(ids: Sequence[int], mark: str = "") -> str:
    return ", ".join(f"{mark}{i}" for i in ids)


# -------------------------------------------------------------------------------- show, compare


def set_lines(rule_set: RuleSet) -> list[str]:
    """A set's name, digest, parameters (beside the defaults), overrides and provenance."""
    lines = [f"rule set {rule_set.label}: angle {rule_set.angle}, activation "
             + ("magnitudes" if rule_set.magnitude else "signed values") + " (shifted as below)",
             f"  {'parameter':<17} {'value':>9} {'default':>9} {'literal':>9}  meaning"]
    for name in NAMES:
        spec = BY_NAME[name]
        lines.append(f"  {name:<17} {getattr(rule_set.params, name):>9.5g} {spec.default:>9.4g} "
                     f"{spec.literal:>9.4g}  {spec.meaning}")
    for key, own in rule_set.pairs.items():
        lines.append(f"  pair {key}: " + ", ".join(f"{k} = {v:.5g}" for k, v in own.items()))
    prov = rule_set.provenance
    if prov.get("source"):
        lines.append(f"source: {prov['source']}")
    fit = prov.get("fit")
    if isinstance(fit, dict):
        lines.append(f"fitted to {fit.get('profiles')} profiles of {fit.get('requests')} requests"
                     + "".join(f"; {what.replace('_', ' ')} {e['fitted']} (default rules "
                               f"{e['default']}) FAP units per bound"
                               for what in ("error", "held_out_error")
                               if isinstance(e := fit.get(what), dict)))
        for name, why in (fit.get("unconstrained") or {}).items():
            lines.append(f"unconstrained: {name} ({why})")
    return lines


def cmd_show(args: argparse.Namespace) -> int:
    print("\n".join(set_lines(_resolved(args.set, args))))
    return 0


def _approved(args: argparse.Namespace) -> tuple[Collected | None, str]:
    """What the review holds to score sets on (None when there is no review to read)."""
    target = args.db or default_target()
    if not args.db and not is_url(str(target)) and not Path(target).exists():
        return None, str(target)
    with open_store(args, readonly=True) as store:
        return collect(store, args.policy), store.location


def cmd_compare(args: argparse.Namespace) -> int:
    a, b = _resolved(args.first, args), _resolved(args.second, args)
    lines = [f"  {'parameter':<17} {a.name[:14]:>14} {b.name[:14]:>14} {'default':>9}"]
    lines += [f"  {n:<17} {getattr(a.params, n):>14.5g} {getattr(b.params, n):>14.5g} "
              f"{getattr(DEFAULT.params, n):>9.4g}" for n in NAMES]
    lines += [f"  {s.name}: pair {k}: " + ", ".join(f"{p} = {v:.5g}" for p, v in own.items())
              for s in (a, b) for k, own in s.pairs.items()]
    found, where = _approved(args)
    if found is None or not found.examples:
        print("\n".join([f"rule sets {a.label} and {b.label}", *lines,
                         f"no approved profile in {where} to score them on"]))
        if args.png:
            raise FapreviewError(f"nothing approved in {where} to draw residuals of; no PNG "
                                 "was written")
        return 0
    sa, sb = score(found.examples, a), score(found.examples, b)
    lines.append(f"mean absolute bound difference against {len(found.examples)} approved "
                 f"profiles of {where}: {a.name} {sa.overall:.1f}, {b.name} {sb.overall:.1f} "
                 "FAP units")
    lines.append(f"  {'FAP':<8} {a.name[:10]:>10} {b.name[:10]:>10}")
    lines += [f"  {f:<8} {sa.per_fap[f]:>10.1f} {sb.per_fap.get(f, 0.0):>10.1f}"
              for f in sorted(sa.per_fap)]
    print("\n".join([f"rule sets {a.label} and {b.label}", *lines]))
    if args.png:
        write_bytes_atomic(args.png, residuals_png(sa, sb, where))
        print(f"wrote {args.png}")
    return 0


# ------------------------------------------------------------------------------------ list, add


def cmd_list(args: argparse.Namespace) -> int:
    with open_store(args, readonly=True) as store:
        rows = store.rule_sets()
        where = store.location
    if not rows:
        print(f"{where} keeps no rule set (the built-in: {', '.join(BUILT_IN)})")
        return 0
    for row in rows:
        print(f"#{row.id:<4} {row.rule_set.label}  by {row.created_by} at {row.created}: "
              f"{row.rule_set.provenance.get('source', '')}")
    return 0


def cmd_add(args: argparse.Namespace) -> int:
    rule_set = load_rule_set(args.file)
    with open_store(args) as store:
        row = store.add_rule_set(rule_set, reviewer(args))
        where = store.location
    print(f"kept in {where} as rule set #{row.id} {row.rule_set.label}")
    return 0
