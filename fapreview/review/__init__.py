"""The review store: requests, candidates, samples and experts' verdicts in one SQLite file or on
a PostgreSQL server (a panel on several machines), the approval policy, and the export of what was
approved.

The app and the command line use only this API (no SQL outside the package)::

    from fapreview.review import Store, export
    with Store.open() as store:                      # db/fapreview.sqlite3, $FAPREVIEW_DB, a path
        request_id = store.add_result(result, "anna")   # or postgresql://anna@host:5432/panel
        store.record_verdict("anna", "12/1", "approve", "convincing", seconds=8.5,
                             uuid=uuid.uuid4())      # the same UUID again on a retry: stored once
        rows = store.candidates(status="approved", policy="majority")
        detail = store.candidate(12)                 # detail.candidate is the core's Candidate
        row = store.add_revision("anna", "12/1", correction, samples=4)  # a new candidate
        chain = store.lineage(row.id)                # the rules' candidate, then each revision
        version = store.data_version()               # changes when another machine commits
        changed = store.statuses_since(mark, "anna") # only what changed since the last look
        export(store, "out", policy="majority", animated=False)
        sid = store.studies.create("pilot", "lena", ["12", "13/1"], panel=["anna", "bob"])
        store.studies.answer(sid, 3, "anna", label="sadness", intensity=3, confidence=4)
                                                     # recognition studies: review/study/
"""

from ..core.review_terms import Target, TargetStatus
from .changes import ChangeMark, StatusChanges
from .db import default_db_path, default_target
from .engine.location import is_url
from .errors import (ExportError, NotAStoreError, ReadOnlyStoreError, SchemaTooNewError,
                     StoreError, StoreRightsError, StoreUnavailableError)
from .export import ExportReport, build_export, export
from .policies import parse_policy
from .policy import AtLeast, Majority, Policy, Tally, Unanimous
from .records import (CandidateDetail, CandidateRow, LineageRow, ProfileRevisionRow, RequestRow,
                      SampleRow, VerdictRow)
from .store import Store

__all__ = [
    "AtLeast", "CandidateDetail", "CandidateRow", "ChangeMark", "ExportError", "ExportReport",
    "LineageRow", "Majority", "ProfileRevisionRow", "StatusChanges",
    "NotAStoreError", "Policy", "ReadOnlyStoreError", "RequestRow", "SampleRow", "SchemaTooNewError",
    "Store", "StoreError", "StoreRightsError", "StoreUnavailableError", "Tally", "Target",
    "TargetStatus", "Unanimous", "VerdictRow", "build_export", "default_db_path", "default_target",
    "export", "is_url", "parse_policy",
]
