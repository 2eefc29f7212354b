"""Helpers of the bad-input tests (issue #13): small library and lexicon files, a mask line.
A module of its own with a name unique in the suite, like the other folders' helpers."""

from __future__ import annotations

import json

MASK3 = " ".join(["0", "0", "1"] + ["0"] * 65)  # a .fap mask line: open_jaw only


def library_text(faps, **profile):
    """A library of one profile, fear-0, with these FAP ranges."""
    return json.dumps({"format": "fapreview-library", "version": 1, "profiles": [
        {"id": "fear-0", "archetype": "fear", "index": 0, "faps": faps,
         "provenance": {"source": "a test"}, **profile}]})


def lexicon_file(tmp_path, *entries, raw=None):
    """A user lexicon file of these entries (or of the text ``raw``)."""
    f = tmp_path / "lex.json"
    f.write_text(raw if raw is not None else json.dumps(
        {"format": "fapreview-lexicon", "version": 1, "entries": list(entries)}))
    return f


def word(term, a=0.5, e=-1.0, **more):
    """A lexicon entry."""
    return {"term": term, "activation": a, "evaluation": e, "source": "a test", **more}


def nested(depth):
    """JSON text of ``depth`` nested arrays."""
    return "[" * depth + "]" * depth
