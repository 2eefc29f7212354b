"""JSON for requests, candidates and samples, in the shape other tools read:

``{"request": {...}, "candidates": [{"id": ..., "pair": [...], "profiles": [k, l],
"faps": {"3": [lo, hi], ...}, "trace": {...}, "samples": [{"seed": ..., "values": {"3": v}}]}]}``

plus ``context`` (angles, t, r, w), ``provenance`` per candidate and the lexicon and library digests.
The review store keeps its columns in the same shape, through the part readers here, so a stored
candidate and a candidates file can never drift apart.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .datafile import read_text
from .errors import FapreviewError
from .generate import Candidate, Options, Request, Result, Sample
from .profile import Profile, ranges_to_dict
from .rules import TraceEntry

FORMAT = "fapreview-candidates"


def trace_to_dict(trace: Mapping[int, TraceEntry]) -> dict[str, dict[str, Any]]:
    return {str(k): v.as_dict() for k, v in sorted(trace.items())}


def candidate_to_dict(c: Candidate) -> dict[str, Any]:
    return {
        "id": c.id,
        "pair": list(c.pair),
        "profiles": list(c.profiles),
        "name": c.profile.name,
        "faps": ranges_to_dict(c.profile.faps),
        "provenance": dict(c.profile.provenance),
        "trace": trace_to_dict(c.trace),
        "samples": [s.as_dict() for s in c.samples],
    }


def result_to_dict(result: Result) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "version": 1,
        "request": result.request.as_dict(),
        "context": dict(result.context),
        "lexicon_digest": result.lexicon_digest,
        "library_digest": result.library_digest,
        "candidates": [candidate_to_dict(c) for c in result.candidates],
    }


def _range(x: Any) -> tuple[int, int] | None:
    return None if x is None else (int(x[0]), int(x[1]))


def _trace_entry(raw: Mapping[str, Any], fap: int) -> TraceEntry:
    get = raw.get
    inputs = get("inputs") or (None, None)
    span = get("raw")
    return TraceEntry(
        fap, str(raw["rule"]), (_range(inputs[0]), _range(inputs[1])),
        (get("r1"), get("r2")), (get("w1"), get("w2")),
        None if span is None else (float(span[0]), float(span[1])),
        _range(get("result")), tuple(get("notes") or ()))


def trace_from_dict(raw: Mapping[str, Any]) -> Mapping[int, TraceEntry]:
    """A trace keyed by FAP number; raises KeyError, TypeError or ValueError when malformed."""
    trace = {}
    for key, entry in raw.items():
        fap = int(key)
        trace[fap] = _trace_entry(entry, fap)
    return MappingProxyType(trace)


def values_from_dict(raw: Mapping[str, Any]) -> Mapping[int, int]:
    """A sample's FAP values keyed by FAP number, in FAP order."""
    return MappingProxyType(dict(sorted((int(k), int(v)) for k, v in raw.items())))


def sample_from_dict(raw: Mapping[str, Any]) -> Sample:
    return Sample(int(raw["seed"]), values_from_dict(raw["values"]))


def _named(raw: Any) -> str:
    """`` (its id)`` for a message about a candidate, when it has one."""
    key = raw.get("id") if isinstance(raw, Mapping) else None
    return f" ({key})" if isinstance(key, str) and key else ""


def candidate_from_dict(raw: Mapping[str, Any], origin: str = "<json>") -> Candidate:
    try:
        name = raw.get("name") or raw["id"]
        profile = Profile.create(name, raw["faps"], None, None, raw.get("provenance") or {})
        samples = tuple(sample_from_dict(s) for s in raw.get("samples") or ())
        return Candidate(str(raw["id"]), tuple(raw.get("pair") or ()),
                         tuple(int(k) for k in raw.get("profiles") or ()), profile,
                         trace_from_dict(raw.get("trace") or {}), samples)
    except FapreviewError as err:
        raise FapreviewError(f"{origin}{_named(raw)}: {err}") from None
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as err:
        raise FapreviewError(
            f"{origin}{_named(raw)}: a candidate is malformed ({type(err).__name__}: {err})") from None


def request_from_dict(raw: Mapping[str, Any], origin: str = "<json>") -> Request:
    try:
        opts = Options(**(raw.get("options") or {}))
        pair = tuple(raw["pair"]) if raw.get("pair") else None
        return Request(raw.get("term"), raw.get("activation"), raw.get("evaluation"),
                       pair, opts)  # type: ignore[arg-type]
    except FapreviewError as err:
        raise FapreviewError(f"{origin}: the request is not valid: {err}") from None
    except (TypeError, AttributeError) as err:
        raise FapreviewError(f"{origin}: the request is malformed ({err})") from None


def result_from_dict(data: Mapping[str, Any], origin: str = "<json>") -> Result:
    if not isinstance(data, Mapping) or not isinstance(data.get("candidates"), list):
        raise FapreviewError(f"{origin}: not a fapreview candidates file (no 'candidates' list)")
    request = request_from_dict(data.get("request") or {}, origin)
    cands = tuple(candidate_from_dict(c, f"{origin}: candidate {i}")
                  for i, c in enumerate(data["candidates"]))
    return Result(request, cands, MappingProxyType(dict(data.get("context") or {})),
                  str(data.get("lexicon_digest", "")), str(data.get("library_digest", "")))


def read_result(path: str | Path) -> Result:
    text = read_text(path, "candidates file", FapreviewError)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise FapreviewError(f"{path}:{err.lineno}: not valid JSON ({err.msg})") from None
    return result_from_dict(data, str(path))
