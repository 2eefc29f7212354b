"""Approval policies that use a recognition study, alone or combined with a verdict policy:
``recognised>=0.6`` (the share of the panel that chose the intended word in the blind phase),
``similarity>=5`` (the median similarity to the intended word, 1-7), and
``majority+recognised>=0.6+similarity>=5`` (every part must approve). A threshold is over the lab
panel unless it names a group: ``recognised[online]>=0.6`` is over the online raters (the runs
that passed the attention check), ``recognised[lab]>=0.6`` the panel's, as the plain form.

A target's figures come from the latest study that has a blind answer on it
(:func:`fapreview.review.study.rows.figures`). Below a threshold, the target is rejected (the
panel did not see what it should show); not tested yet, it is pending; otherwise the verdict
policy, if any, decides. The listing's SQL stays the verdict policy's (the fast path): the study's
part is applied over its rows here.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import NamedTuple

from ...core.review_terms import Status, Target
from ..engine.base import Tx
from ..errors import PolicyError
from ..policy import Policy, Tally, parse_verdict_policy
from . import rows
from .records import GROUPS, Figures, Group

_RULE = re.compile(r"^(recogni[sz]ed|similarity)\s*(?:\[\s*(\w+)\s*\])?\s*>=\s*([0-9]*\.?[0-9]+)$")
RULES_HELP = "recognised>=R (share 0-1 of the panel that chose the intended word), similarity>=S " \
             "(median 1-7), over the lab panel or a named group (recognised[online]>=0.6), alone " \
             "or joined to a verdict policy with + (majority+recognised>=0.6)"


class StudyRule(NamedTuple):
    """One threshold on a study's figure (``recognised`` or ``similarity``) over one group."""

    figure: str
    threshold: float
    group: Group = "lab"

    def passes(self, figures: Figures | None) -> bool | None:
        """True or False by the figure; None when the target has no such figure yet."""
        value = None if figures is None else (
            figures.recognised if self.figure == "recognised" else figures.similarity)
        return None if value is None else value >= self.threshold - 1e-9

    def __str__(self) -> str:
        group = "" if self.group == "lab" else f"[{self.group}]"
        return f"{self.figure}{group}>={self.threshold:g}"


class StudyPolicy(Policy):
    """A verdict policy (or none) and study thresholds, all of which must approve. On a tally
    alone it decides as its verdict policy (pending without one); :meth:`decide` adds the study."""

    def __init__(self, base: Policy | None, rules: Sequence[StudyRule]) -> None:
        self.base = base
        self.rules = tuple(rules)
        self.name = "+".join(([base.name] if base else []) + [str(r) for r in self.rules])

    def approves(self, tally: Tally) -> bool:
        return self.base is not None and self.base.approves(tally)

    def status(self, tally: Tally) -> Status:
        return self.base.status(tally) if self.base is not None else "pending"

    @property
    def groups(self) -> tuple[Group, ...]:
        return tuple(g for g in GROUPS if any(r.group == g for r in self.rules))

    def decide(self, base: Status, figures: Mapping[Group, Figures | None]) -> Status:
        """The target's status from its verdict policy's status and its study figures per group."""
        passed = [rule.passes(figures.get(rule.group)) for rule in self.rules]
        if False in passed:
            return "rejected"
        if self.base is not None and base == "rejected":
            return "rejected"
        measured = all(p is True for p in passed)
        if measured and (self.base is None or base == "approved"):
            return "approved"
        return "pending"


def parse_study_policy(text: str) -> StudyPolicy:
    """``majority+recognised>=0.6``, ``similarity>=5``, ...: study thresholds, after a verdict
    policy or alone."""
    base: Policy | None = None
    rules: list[StudyRule] = []
    for part in (p.strip() for p in text.split("+")):
        if not part:
            raise PolicyError(f"the policy {text!r} has an empty part around a + sign")
        match = _RULE.match(part)
        if match:
            figure = "recognised" if match[1].startswith("recogni") else "similarity"
            threshold = float(match[3])
            limit = 1.0 if figure == "recognised" else 7.0
            if not 0 <= threshold <= limit:
                raise PolicyError(f"{part}: {figure} thresholds are 0-{limit:g}")
            group = (match[2] or "lab").lower()
            if group not in GROUPS:
                raise PolicyError(f"{part}: the groups of raters are {' and '.join(GROUPS)}, not "
                                  f"{match[2]!r}")
            rules.append(StudyRule(figure, threshold, group))
        elif base is None and not rules:
            base = parse_verdict_policy(part)
        else:
            raise PolicyError(f"{part!r} in the policy {text!r}: after a verdict policy come study "
                              f"thresholds only ({RULES_HELP})")
    if not rules:
        raise PolicyError(f"the policy {text!r} names no study threshold ({RULES_HELP})")
    return StudyPolicy(base, rules)


class StudyDecider:
    """A study policy with the figures of the candidates being listed, read once per group it
    uses; ``figures`` holds every target any of them tested."""

    def __init__(self, policy: StudyPolicy,
                 by_group: Mapping[Group, Mapping[Target, Figures]]) -> None:
        self.policy = policy
        self.by_group = by_group
        self.figures: dict[Target, Figures] = {}
        for group in reversed(policy.groups):
            self.figures.update(by_group.get(group, {}))

    def __call__(self, base: Status, target: Target) -> Status:
        return self.policy.decide(base, {g: f.get(target) for g, f in self.by_group.items()})


def decider(tx: Tx, policy: Policy, ids: Sequence[int] | None) -> StudyDecider | None:
    """The study part of ``policy`` over the candidates ``ids`` (all for None); None for a plain
    verdict policy, which the listing decides alone."""
    if not isinstance(policy, StudyPolicy):
        return None
    return StudyDecider(policy, {g: rows.figures(tx, ids, g) for g in policy.groups})
