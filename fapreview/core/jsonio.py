"""JSON for requests, candidates and samples, in the shape other tools read:

``{"request": {...}, "candidates": [{"id": ..., "pair": [...], "profiles": [k, l],
"faps": {"3": [lo, hi], ...}, "trace": {...}, "samples": [{"seed": ..., "values": {"3": v}}]}]}``

plus ``context`` (angles, t, r, w), ``provenance`` per candidate and the lexicon and library digests.
The review store keeps its columns in the same shape, through the part readers here, so a stored
candidate and a candidates file can never drift apart.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .datafile import loads, read_text
from .errors import FapreviewError, brief
from .generate import Candidate, Options, Request, Result, Sample
from .numbers import real_number
from .profile import Profile, fap_key, ranges_to_dict
from .rules import NO_PARAMS, TraceEntry
from .values import BOUNDS, fap_value, whole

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
    if x is None:
        return None
    if not isinstance(x, (list, tuple)) or len(x) != 2:
        raise ValueError(f"a range is two numbers [lo, hi], got {brief(x)}")
    return whole(x[0], "a bound", ValueError), whole(x[1], "a bound", ValueError)


def _real(x: Any, what: str) -> float | None:
    """A trace's ratio, weight or raw bound: None or a finite number."""
    if x is None:
        return None
    return real_number(x, what, ValueError)


def _finite(x: Any, what: str) -> float:
    """A raw bound: a finite number (None is not one)."""
    value = _real(x, what)
    if value is None:
        raise ValueError(f"{what} is null, not a finite number")
    return float(value)


def _trace_entry(raw: Mapping[str, Any], fap: int) -> TraceEntry:
    get = raw.get
    inputs = get("inputs") or (None, None)
    span = get("raw")
    notes = get("notes") or ()
    if not isinstance(raw["rule"], str) or not isinstance(notes, (list, tuple)) \
            or not all(isinstance(n, str) for n in notes) or len(inputs) != 2:
        raise ValueError(f"the trace of FAP {fap} is malformed")
    if span is not None and (not isinstance(span, list) or len(span) != 2):
        raise ValueError(f"the trace of FAP {fap}: raw is {brief(span)}, not [lo, hi]")
    return TraceEntry(
        fap, raw["rule"], (_range(inputs[0]), _range(inputs[1])),
        (_real(get("r1"), "r1"), _real(get("r2"), "r2")), (_real(get("w1"), "w1"), _real(get("w2"), "w2")),
        None if span is None else (_finite(span[0], "raw"), _finite(span[1], "raw")),
        _range(get("result")), tuple(notes), _params(get("params"), fap))


def _params(raw: Any, fap: int) -> Mapping[str, float]:
    """A trace entry's rule set parameters by name (none in entries written before them)."""
    if raw is None:
        return NO_PARAMS
    if not isinstance(raw, Mapping) or not all(isinstance(k, str) for k in raw):
        raise ValueError(f"the trace of FAP {fap}: params is {brief(raw)}, not an object of "
                         "numbers")
    return MappingProxyType({k: _finite(v, f"the parameter {k}") for k, v in raw.items()})


def trace_from_dict(raw: Mapping[str, Any]) -> Mapping[int, TraceEntry]:
    """A trace keyed by FAP number; raises KeyError, TypeError or ValueError when malformed."""
    trace = {}
    for key, entry in raw.items():
        fap = fap_key(key, "the trace")
        trace[fap] = _trace_entry(entry, fap)
    return MappingProxyType(trace)


def values_from_dict(raw: Mapping[str, Any]) -> Mapping[int, int]:
    """A sample's FAP values keyed by FAP number, in FAP order: whole numbers, each within its
    FAP's bound (:data:`~fapreview.core.values.BOUNDS`)."""
    if not isinstance(raw, Mapping):
        raise FapreviewError(f"a sample's values are an object {{\"3\": v, ...}}, got {brief(raw)}")
    values = {}
    for key, value in raw.items():
        fap = fap_key(key, "the sample")
        if type(value) is int and -BOUNDS[fap] <= value <= BOUNDS[fap]:
            values[fap] = value  # the common case, without building a message
        else:
            values[fap] = fap_value(fap, value, f"the sample's FAP {fap}", FapreviewError)
    return MappingProxyType(dict(sorted(values.items())))


def sample_from_dict(raw: Mapping[str, Any]) -> Sample:
    return Sample(whole(raw["seed"], "a sample's seed", ValueError), values_from_dict(raw["values"]))


def _named(raw: Any) -> str:
    """`` (its id)`` for a message about a candidate, when it has one."""
    key = raw.get("id") if isinstance(raw, Mapping) else None
    return f" ({key})" if isinstance(key, str) and key else ""


def _texts(raw: Any, what: str) -> tuple[str, ...]:
    if not isinstance(raw, (list, tuple)) or not all(isinstance(x, str) and x for x in raw):
        raise ValueError(f"{what} is {brief(raw)}, not a list of names")
    return tuple(raw)


def candidate_from_dict(raw: Mapping[str, Any], origin: str = "<json>") -> Candidate:
    try:
        cid, name = raw["id"], raw.get("name") or raw["id"]
        if not (isinstance(cid, str) and cid and isinstance(name, str)):
            raise ValueError(f"its id and name are text, got {brief(cid)} and {brief(name)}")
        provenance = raw.get("provenance") or {}
        if not isinstance(provenance, Mapping):
            raise ValueError(f"its provenance is {brief(provenance)}, not an object")
        profile = Profile.create(name, raw["faps"], None, None, provenance)
        samples = tuple(sample_from_dict(s) for s in raw.get("samples") or ())
        return Candidate(cid, _texts(raw.get("pair") or [], "its pair"),
                         tuple(whole(k, "a profile index", ValueError) for k in raw.get("profiles") or ()),
                         profile, trace_from_dict(raw.get("trace") or {}), samples)
    except FapreviewError as err:
        raise FapreviewError(f"{origin}{_named(raw)}: {err}") from None
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as err:
        raise FapreviewError(
            f"{origin}{_named(raw)}: a candidate is malformed ({type(err).__name__}: "
            f"{brief(str(err), 120)})") from None


def request_from_dict(raw: Mapping[str, Any], origin: str = "<json>") -> Request:
    try:
        opts = Options(**(raw.get("options") or {}))
        pair = tuple(raw["pair"]) if raw.get("pair") else None
        return Request(raw.get("term"), raw.get("activation"), raw.get("evaluation"),
                       pair, opts)
    except FapreviewError as err:
        raise FapreviewError(f"{origin}: the request is not valid: {err}") from None
    except (TypeError, AttributeError, ValueError, OverflowError) as err:
        raise FapreviewError(f"{origin}: the request is malformed ({brief(str(err), 120)})") from None


def result_from_dict(data: Mapping[str, Any], origin: str = "<json>") -> Result:
    if not isinstance(data, Mapping) or not isinstance(data.get("candidates"), list):
        raise FapreviewError(f"{origin}: not a fapreview candidates file (no 'candidates' list)")
    context = data.get("context") or {}
    digests = (data.get("lexicon_digest", ""), data.get("library_digest", ""))
    if not isinstance(context, Mapping) or not all(isinstance(d, str) for d in digests):
        raise FapreviewError(f"{origin}: the context is an object and the digests are text")
    request = request_from_dict(data.get("request") or {}, origin)
    cands = tuple(candidate_from_dict(c, f"{origin}: candidate {i}")
                  for i, c in enumerate(data["candidates"]))
    return Result(request, cands, MappingProxyType(dict(context)), *digests)


def read_result(path: str | Path) -> Result:
    """A candidates file (what ``generate --json`` prints), read as every JSON file is."""
    text = read_text(path, "candidates file", FapreviewError)
    return result_from_dict(loads(text, str(path), FapreviewError), str(path))
