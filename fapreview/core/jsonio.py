"""JSON for requests, candidates and samples, in the shape other tools read:

``{"request": {...}, "candidates": [{"id": ..., "pair": [...], "profiles": [k, l],
"faps": {"3": [lo, hi], ...}, "trace": {...}, "samples": [{"seed": ..., "values": {"3": v}}]}]}``

plus ``context`` (angles, t, r, w), ``provenance`` per candidate and the lexicon and library digests.
:func:`dumps` is canonical (sorted keys, fixed separators) so equal data gives equal bytes.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .datafile import read_text
from .errors import FapreviewError
from .generate import Candidate, Options, Request, Result, Sample
from .profile import Profile
from .rules import TraceEntry

FORMAT = "fapreview-candidates"


def candidate_to_dict(c: Candidate) -> dict[str, Any]:
    return {
        "id": c.id,
        "pair": list(c.pair),
        "profiles": list(c.profiles),
        "name": c.profile.name,
        "faps": {str(k): [lo, hi] for k, (lo, hi) in c.profile.faps.items()},
        "provenance": dict(c.profile.provenance),
        "trace": {str(k): v.as_dict() for k, v in sorted(c.trace.items())},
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


def _finite(obj: Any) -> Any:
    if isinstance(obj, float) and not math.isfinite(obj):
        raise FapreviewError(f"cannot write {obj} to JSON")
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def dumps(obj: Any, indent: int | None = 1) -> str:
    """Canonical JSON text: sorted keys, no NaN, a final newline."""
    return json.dumps(_finite(obj), sort_keys=True, indent=indent, allow_nan=False,
                      ensure_ascii=False) + "\n"


def _trace_from(raw: Mapping[str, Any], fap: int) -> TraceEntry:
    def rng(x: Any) -> tuple[int, int] | None:
        return None if x is None else (int(x[0]), int(x[1]))

    inputs = raw.get("inputs") or [None, None]
    return TraceEntry(
        fap=fap, rule=str(raw["rule"]), inputs=(rng(inputs[0]), rng(inputs[1])),
        r=(raw.get("r1"), raw.get("r2")), w=(raw.get("w1"), raw.get("w2")),
        raw=None if raw.get("raw") is None else (float(raw["raw"][0]), float(raw["raw"][1])),
        result=rng(raw.get("result")), notes=tuple(raw.get("notes") or ()))


def candidate_from_dict(raw: Mapping[str, Any], origin: str = "<json>") -> Candidate:
    try:
        name = raw.get("name") or raw["id"]
        profile = Profile.create(name, raw["faps"], None, None, raw.get("provenance") or {})
        trace = {int(k): _trace_from(v, int(k)) for k, v in (raw.get("trace") or {}).items()}
        samples = tuple(
            Sample(int(s["seed"]), MappingProxyType({int(k): int(v) for k, v in s["values"].items()}))
            for s in raw.get("samples") or ())
        return Candidate(str(raw["id"]), tuple(raw.get("pair") or ()),
                         tuple(int(k) for k in raw.get("profiles") or ()), profile,
                         MappingProxyType(trace), samples)
    except FapreviewError as err:
        raise FapreviewError(f"{origin}: {err}") from None
    except (KeyError, TypeError, ValueError, IndexError) as err:
        raise FapreviewError(f"{origin}: a candidate is malformed ({type(err).__name__}: {err})") from None


def result_from_dict(data: Mapping[str, Any], origin: str = "<json>") -> Result:
    if not isinstance(data, Mapping) or not isinstance(data.get("candidates"), list):
        raise FapreviewError(f"{origin}: not a fapreview candidates file (no 'candidates' list)")
    req = data.get("request") or {}
    try:
        opts = Options(**(req.get("options") or {}))
        pair = tuple(req["pair"]) if req.get("pair") else None
        request = Request(req.get("term"), req.get("activation"), req.get("evaluation"),
                          pair, opts)  # type: ignore[arg-type]
    except FapreviewError as err:
        raise FapreviewError(f"{origin}: the request is not valid: {err}") from None
    except TypeError as err:
        raise FapreviewError(f"{origin}: the request is malformed ({err})") from None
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
