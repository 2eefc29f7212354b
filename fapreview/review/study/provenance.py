"""What an exported profile says of the studies that tested it: its own figures (when the
candidate's range centres were an item) and each sample's, from the latest study that tested
each, so that an approval under ``recognised>=0.6`` shows the numbers it rests on."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ...core.review_terms import Target
from ..records import CandidateDetail
from .records import Figures


def study_provenance(detail: CandidateDetail, figures: Mapping[Target, Figures]) -> dict[str, Any] | None:
    """The ``study`` entry of a profile's provenance, or None when no study tested it (so that an
    export without studies is byte for byte what it was)."""
    own = figures.get(detail.row.target)
    samples = {str(s.index): figures[s.target].as_dict() for s in detail.samples
               if s.target in figures}
    if own is None and not samples:
        return None
    return {"source": "fapreview recognition studies (the latest that tested each face)",
            "candidate": None if own is None else own.as_dict(), "samples": samples}
