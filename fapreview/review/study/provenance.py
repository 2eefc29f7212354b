"""What an exported profile says of the studies that tested it: its own figures (when the
candidate's range centres were an item) and each sample's, from the latest study that tested
each, the lab panel's and the online raters', so that an approval under ``recognised>=0.6`` or
``recognised[online]>=0.6`` shows the numbers it rests on."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ...core.review_terms import Target
from ..records import CandidateDetail
from .records import Figures


def study_provenance(detail: CandidateDetail, figures: Mapping[Target, Figures],
                     online: Mapping[Target, Figures] | None = None) -> dict[str, Any] | None:
    """The ``study`` entry of a profile's provenance, or None when no study tested it (so that an
    export without studies is byte for byte what it was): the lab panel's figures, and under
    ``online`` the online raters' when some were imported (absent otherwise, for the same
    reason)."""
    lab = _figures(detail, figures)
    away = _figures(detail, online or {})
    if lab is None and away is None:
        return None
    out: dict[str, Any] = {"source": "fapreview recognition studies (the latest that tested each face)",
                           **(lab or {"candidate": None, "samples": {}})}
    if away is not None:
        out["online"] = away
    return out


def _figures(detail: CandidateDetail, figures: Mapping[Target, Figures]) -> dict[str, Any] | None:
    own = figures.get(detail.row.target)
    samples = {str(s.index): figures[s.target].as_dict() for s in detail.samples
               if s.target in figures}
    if own is None and not samples:
        return None
    return {"candidate": None if own is None else own.as_dict(), "samples": samples}
