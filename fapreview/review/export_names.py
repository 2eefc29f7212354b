"""The names of an export's `.fap` files: what each holds, distinct, stable and ASCII.

``depressed_fear0+sadness0_sample1.fap`` is sample 1 (counted from 1, as the app counts) of
candidate fear0+sadness0 of the request for "depressed". A word asked twice, or two words with one
ASCII form ("très inquiet", "tres inquiet"), would share that name, so each request gets the first
free name in request order (``depressed``, ``depressed-2``, ...), over every request in the store
and not only the approved ones: a request keeps its name however many approvals come later.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from ..core.names import ascii_token, sample_stem, unique_name
from .records import CandidateDetail, SampleRow


def request_names(details: Iterable[CandidateDetail]) -> dict[int, str]:
    """Request id -> the ASCII name of its files, each distinct, given in request order."""
    labels = {d.request.id: d.request.request.label.token for d in details}
    names: dict[int, str] = {}
    taken: set[str] = set()
    for request_id in sorted(labels):
        name = unique_name(ascii_token(labels[request_id]), taken)
        taken.add(name)
        names[request_id] = name
    return names


def sample_file(detail: CandidateDetail, sample: SampleRow, names: Mapping[int, str]) -> str:
    """The `.fap` file of one sample of a candidate."""
    return f"{sample_stem(names[detail.request.id], detail.row.key, sample.index + 1)}.fap"
