"""The review store: requests, candidates, samples and experts' verdicts in one SQLite file, the
approval policy, and the export of what was approved.

The app and the command line use only this API (no SQL outside the package)::

    from fapreview.review import Store, export
    with Store.open() as store:                      # db/fapreview.sqlite3, $FAPREVIEW_DB or a path
        request_id = store.add_result(result, "anna")   # a core Result
        store.record_verdict("anna", "12/0", "approve", "convincing", seconds=8.5)
        rows = store.candidates(status="approved", policy="majority")
        detail = store.candidate(12)                 # detail.candidate is the core's Candidate
        export(store, "out", policy="majority", animated=False)
"""

from .db import default_db_path
from .errors import ExportError, NotAStoreError, ReadOnlyStoreError, SchemaTooNewError, StoreError
from .export import ExportReport, build_export, export
from .policy import AtLeast, Majority, Policy, Tally, Unanimous, parse_policy
from .records import (CandidateDetail, CandidateRow, RequestRow, SampleRow, Target, TargetStatus,
                      VerdictRow)
from .store import Store

__all__ = [
    "AtLeast", "CandidateDetail", "CandidateRow", "ExportError", "ExportReport", "Majority",
    "NotAStoreError", "Policy", "ReadOnlyStoreError", "RequestRow", "SampleRow", "SchemaTooNewError",
    "Store", "StoreError", "Tally", "Target", "TargetStatus", "Unanimous", "VerdictRow",
    "build_export", "default_db_path", "export", "parse_policy",
]
