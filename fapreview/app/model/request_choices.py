"""What the request form offers and says: the lexicon's words as listed, the wheel's points, the
pair the core picks for a point, and the line that tells the expert what a choice will generate.

The pair always comes from the core (:func:`fapreview.core.generate.choose_pair`), so the form and
the wheel never guess a rule.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ...core import generate as gen
from ...core.errors import FapreviewError
from ...core.lexicon import Entry, Lexicon
from ...core.library import Library
from ...core.ruleset import DEFAULT, LITERAL, RuleSet
from ...core.wheel import angle

PairFor = Callable[[float, float], tuple[str, str] | None]


@dataclass(frozen=True)
class WheelPoint:
    """A word or an archetype as the wheel plots it."""

    term: str
    activation: float
    evaluation: float
    archetype: str | None
    provisional: bool


@dataclass(frozen=True)
class Choice:
    """A chosen word or point as the form shows it: the line under the wheel, and the point, pair
    and word that the wheel highlights."""

    text: str
    point: tuple[float, float]
    pair: tuple[str, str] | None
    term: str | None = None


def wheel_points(lexicon: Lexicon) -> list[WheelPoint]:
    """Every lexicon word with its position; anchors carry their archetype."""
    return [WheelPoint(e.term, e.activation, e.evaluation, e.anchor_of, e.provisional)
            for e in sorted(lexicon.values(), key=lambda e: e.term)]


def wheel_pair(lexicon: Lexicon, library: Library, activation: float, evaluation: float,
               options: gen.Options | None = None) -> tuple[str, str] | None:
    """The two archetypes whose arc holds the point, as the core picks them (None at the origin
    or when the core cannot pick)."""
    try:
        omega = angle(activation, evaluation, "atan2")
        req = gen.Request(None, activation, evaluation, None, options or gen.Options())
        pair, _why = gen.choose_pair(req, lexicon, library, None, omega)
    except FapreviewError:
        return None
    return pair


def entry_label(entry: Entry) -> str:
    """How the word picker lists an entry: provisional ones are marked."""
    tags = []
    if entry.anchor_of:
        tags.append(f"anchor of {entry.anchor_of}")
    if entry.provisional:
        tags.append("provisional")
    suffix = f"  ({', '.join(tags)})" if tags else ""
    return f"{entry.term}  a={entry.activation:+.1f} e={entry.evaluation:+.1f}{suffix}"


def word_choice(entry: Entry, pair_for: PairFor) -> Choice:
    """A lexicon word: its own pair, the wheel's pair for its point, or (a word of an archetype's
    own category) that archetype alone, which the wheel highlights as a pair of one."""
    if entry.category and not entry.pair:
        pair, how = None, f"same category as {entry.category}"
    else:
        pair = entry.pair or pair_for(entry.activation, entry.evaluation)
        how = f"pair {pair[0]} + {pair[1]}" if pair else "no pair"
    mark = " — PROVISIONAL: " + (entry.reason or "") if entry.provisional else ""
    text = (f"Word: {entry.term} (a={entry.activation:+.2f}, e={entry.evaluation:+.2f}), "
            f"{how}{mark}")
    shown = pair if pair else ((entry.category,) * 2 if entry.category else None)
    return Choice(text, (entry.activation, entry.evaluation), shown, entry.term)


def point_choice(activation: float, evaluation: float, pair_for: PairFor) -> Choice:
    """A point clicked on the wheel, between the two archetypes whose arc holds it."""
    pair = pair_for(activation, evaluation)
    how = f"between {pair[0]} and {pair[1]}" if pair else "no arc holds it"
    return Choice(f"Point: a={activation:+.2f}, e={evaluation:+.2f}, {how}",
                  (activation, evaluation), pair)


@dataclass(frozen=True)
class RulesChoice:
    """A rule set the form offers: how it is listed, what it says, and the set."""

    text: str
    tip: str
    rule_set: RuleSet

    @property
    def is_default(self) -> bool:
        return self.rule_set.generates_as(DEFAULT)


def rules_choices(kept: Sequence[RuleSet]) -> list[RulesChoice]:
    """fapreview's default rules, the paper's literal ones, then each set the review keeps
    (the latest of each name first; the others by their digest too)."""
    out = [RulesChoice("default", str(DEFAULT.provenance["source"]), DEFAULT),
           RulesChoice("literal", str(LITERAL.provenance["source"]), LITERAL)]
    seen: set[str] = set()
    for rule_set in reversed(list(kept)):
        text = rule_set.name if rule_set.name not in seen else rule_set.label
        seen.add(rule_set.name)
        out.append(RulesChoice(text, f"{rule_set.label}: {rule_set.provenance.get('source', '')}",
                               rule_set))
    return out


def options_with(chosen: RulesChoice, plain: gen.Options) -> gen.Options:
    """``plain`` (the form's options) made with the chosen rule set: as they are for the
    default rules, with the set instead of the rule options for another."""
    if chosen.is_default:
        return plain
    base = {k: v for k, v in plain.as_dict().items()
            if k in ("samples", "seed", "sigma_divisor", "clamp")}
    return gen.Options(**base, rules=chosen.rule_set)
