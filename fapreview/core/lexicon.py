"""The lexicon: emotion words as points (activation, evaluation) on Whissell's wheel.

The packaged file holds the paper's Table 1 plus two provisional entries (disgusted, guilty); a
user file adds or overrides entries. Every entry says where its numbers came from, and provisional
ones say why they exist, because a reviewer must be able to tell a published figure from a stand-in.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .datafile import canonical_sha256, parse_json, read_text
from .errors import FapreviewError, LexiconError, UnknownTermError, brief
from .wheel import scale_problem

ARCHETYPES: tuple[str, ...] = ("joy", "sadness", "anger", "fear", "disgust", "surprise")
FORMAT = "fapreview-lexicon"
#: The longest word a lexicon holds or a request names.
MAX_TERM = 100


@dataclass(frozen=True)
class Entry:
    term: str
    activation: float
    evaluation: float
    source: str
    anchor_of: str | None = None
    category: str | None = None
    pair: tuple[str, str] | None = None
    provisional: bool = False
    reason: str | None = None
    note: str | None = None
    origin: str = "packaged"
    removed: bool = False  # a user file's {"term": ..., "remove": true}

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "term": self.term,
            "activation": self.activation,
            "evaluation": self.evaluation,
            "source": self.source,
        }
        for key in ("anchor_of", "category", "reason", "note"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        if self.pair is not None:
            out["pair"] = list(self.pair)
        if self.provisional:
            out["provisional"] = True
        return out


def _number(raw: Any, what: str) -> float:
    problem = scale_problem(raw, what)
    if problem:
        raise LexiconError(problem)
    return float(raw)


def _text(raw: Any, what: str) -> str | None:
    if raw is not None and not isinstance(raw, str):
        raise LexiconError(f"{what} must be text, got {brief(raw)}")
    return raw


def check_term(term: Any, error: type[FapreviewError] = LexiconError) -> str:
    """A word as the lexicon keys it (stripped, lower case), or ``error`` saying why it is none."""
    if not isinstance(term, str):
        raise error(f"a word is text, got {brief(term)}")
    key = term.strip().lower()
    if not key:
        raise error("the word is empty: give an emotion word (`fapreview lexicon` lists them)")
    if len(key) > MAX_TERM:
        raise error(f"the word {brief(key)} has {len(key)} characters; words have at most {MAX_TERM}")
    return key


def _archetype(raw: Any, what: str) -> str:
    if raw not in ARCHETYPES:
        raise LexiconError(f"{what} is {brief(raw)}, not one of {', '.join(ARCHETYPES)}")
    return str(raw)


def parse_entry(raw: Any, origin: str) -> Entry:
    """One entry from its JSON object; ``origin`` names the file for error messages."""
    if not isinstance(raw, dict) or "term" not in raw:
        raise LexiconError(f"{origin}: every entry needs a 'term' (a word), got {brief(raw)}")
    try:
        term = check_term(raw["term"])
    except LexiconError as err:
        raise LexiconError(f"{origin}: {err}") from None
    where = f"{origin}: entry {term!r}"
    if raw.get("remove") is True:
        if set(raw) - {"term", "remove", "source", "reason"}:
            raise LexiconError(f"{where}: a removal holds only 'term' and 'remove' (and a reason)")
        return Entry(term, math.nan, math.nan, "removed", origin=origin,
                     reason=_text(raw.get("reason"), f"{where}: 'reason'"), removed=True)
    known = {"term", "activation", "evaluation", "source", "anchor_of", "category", "pair",
             "provisional", "reason", "note"}
    unknown = sorted(set(raw) - known)
    if unknown:
        raise LexiconError(f"{where}: unknown field(s) {', '.join(brief(u) for u in unknown)}")
    source = raw.get("source")
    if not isinstance(source, str) or not source.strip():
        raise LexiconError(f"{where}: 'source' must say where the numbers came from")
    pair = raw.get("pair")
    if pair is not None:
        if not isinstance(pair, list) or len(pair) != 2 or pair[0] == pair[1]:
            raise LexiconError(f"{where}: 'pair' must name two different archetypes")
        pair = (_archetype(pair[0], f"{where}: pair"), _archetype(pair[1], f"{where}: pair"))
    anchor = raw.get("anchor_of")
    if anchor is not None:
        anchor = _archetype(anchor, f"{where}: anchor_of")
    category = raw.get("category")
    if category is not None:
        category = _archetype(category, f"{where}: category")
    if anchor is not None and category not in (None, anchor):
        raise LexiconError(f"{where}: the anchor of {anchor} cannot belong to category {category}")
    provisional = raw.get("provisional", False)
    if not isinstance(provisional, bool):
        raise LexiconError(f"{where}: 'provisional' must be true or false")
    reason = _text(raw.get("reason"), f"{where}: 'reason'")
    if provisional and not (isinstance(reason, str) and reason.strip()):
        raise LexiconError(f"{where}: a provisional entry must give its 'reason'")
    return Entry(
        term=term,
        activation=_number(raw.get("activation"), f"{where}: activation"),
        evaluation=_number(raw.get("evaluation"), f"{where}: evaluation"),
        source=source.strip(),
        anchor_of=anchor,
        category=anchor or category,
        pair=pair,
        provisional=provisional,
        reason=reason,
        note=_text(raw.get("note"), f"{where}: 'note'"),
        origin=origin,
    )


def _read_entries(text: str, origin: str) -> list[Entry]:
    """The entries of one file, each word at most once and each archetype anchored at most once
    (in one file a second entry would silently win over the first)."""
    data = parse_json(text, origin, FORMAT, "lexicon file", LexiconError)
    entries = data.get("entries")
    if not isinstance(entries, list):
        raise LexiconError(f"{origin}: 'entries' must be a list")
    out = [parse_entry(raw, origin) for raw in entries]
    seen: dict[str, int] = {}
    anchored: dict[str, str] = {}
    for i, entry in enumerate(out):
        if entry.term in seen:
            raise LexiconError(f"{origin}: the file gives {entry.term!r} twice (entries "
                               f"{seen[entry.term] + 1} and {i + 1}); keep one")
        seen[entry.term] = i
        if entry.anchor_of is not None:
            if entry.anchor_of in anchored:
                raise LexiconError(f"{origin}: {entry.anchor_of} is anchored twice, by "
                                   f"{anchored[entry.anchor_of]!r} and {entry.term!r}; keep one")
            anchored[entry.anchor_of] = entry.term
    return out


class Lexicon(Mapping[str, Entry]):
    """Term -> :class:`Entry`, read-only, with the six archetypes' anchors."""

    def __init__(self, entries: Mapping[str, Entry]) -> None:
        self._entries = MappingProxyType(dict(entries))
        anchors: dict[str, Entry] = {}
        for entry in self._entries.values():
            if entry.anchor_of is not None:
                if entry.anchor_of in anchors:
                    raise LexiconError(
                        f"{entry.origin}: {entry.anchor_of} has two anchors, "
                        f"{anchors[entry.anchor_of].term!r} and {entry.term!r}"
                    )
                anchors[entry.anchor_of] = entry
        self.anchors: Mapping[str, Entry] = MappingProxyType(anchors)

    def __getitem__(self, term: str) -> Entry:
        return self._entries[term]

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def lookup(self, term: str) -> Entry:
        """The entry for ``term``, or an error that suggests the nearest words."""
        key = check_term(term)
        if key in self._entries:
            return self._entries[key]
        for entry in self._entries.values():  # an archetype's name means its anchor
            if entry.anchor_of == key:
                return entry
        names = list(self._entries) + [a for a in self.anchors]
        raise UnknownTermError(term, difflib.get_close_matches(key, names, n=3, cutoff=0.5)
                               or sorted(self._entries)[:3])

    def anchor(self, archetype: str) -> Entry:
        try:
            return self.anchors[archetype]
        except KeyError:
            raise LexiconError(
                f"the lexicon has no anchor word for {archetype!r} (an entry with anchor_of)"
            ) from None

    @property
    def digest(self) -> str:
        """sha256 of the entries in canonical form, recorded with every request."""
        return canonical_sha256([self._entries[k].as_dict() for k in sorted(self._entries)])


PACKAGED = "fapreview/core/data/lexicon.json"


def load_lexicon(user_file: str | Path | None = None) -> Lexicon:
    """The packaged lexicon, with the entries of ``user_file`` added, overriding by term, or
    removing a term (``{"term": "worried", "remove": true}``)."""
    text = resources.files("fapreview.core").joinpath("data/lexicon.json").read_text("utf-8")
    entries = {e.term: e for e in _read_entries(text, PACKAGED)}
    if user_file is not None:
        path = Path(user_file)
        user_text = read_text(path, "lexicon file", LexiconError)
        for entry in _read_entries(user_text, str(path)):
            if entry.removed:
                if entry.term not in entries:
                    raise LexiconError(f"{path}: entry {entry.term!r} removes a word the lexicon "
                                       "does not hold")
                if entries[entry.term].anchor_of is not None:
                    raise LexiconError(f"{path}: {entry.term!r} anchors "
                                       f"{entries[entry.term].anchor_of}; replace it instead")
                del entries[entry.term]
                continue
            # A user entry that anchors an archetype replaces the packaged anchor.
            if entry.anchor_of is not None:
                for old in list(entries.values()):
                    if old.anchor_of == entry.anchor_of and old.term != entry.term:
                        entries[old.term] = replace(old, anchor_of=None)
            entries[entry.term] = entry
    return Lexicon(entries)
