"""Every approval policy by its name: one over the verdicts alone (``majority``, ``unanimous``,
``at-least-K``: :mod:`.policy`), a recognition study's thresholds (``recognised>=0.6``,
``similarity>=5``: :mod:`.study.approval`), or both joined with ``+``
(``majority+recognised>=0.6``). The store, the export and the command line read a policy here.
"""

from __future__ import annotations

from .policy import DEFAULT_POLICY, Policy, parse_verdict_policy
from .study.approval import parse_study_policy


def parse_policy(text: str | Policy | None) -> Policy:
    """The policy ``text`` names (a policy given is taken as it is; None gives the default)."""
    if text is None:
        return DEFAULT_POLICY
    if isinstance(text, Policy):
        return text
    word = text.strip().lower()
    if "+" in word or ">=" in word:  # a policy that uses a recognition study
        return parse_study_policy(word)
    return parse_verdict_policy(text)
