"""The store port over the real review store: the only module of the app that knows the store's
classes. No SQL here (the store does that) and no Qt, so the model's tests run on a real database
with Qt absent; this module only converts the store's typed rows into the model's plain types.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Self

from ...core.correction import Correction
from ...core.generate import Result
from ...core.profile import Profile
from ...core.review_terms import Target, TargetStatus, Verdict
from ...core.ruleset import RuleSet
from ...review import (ExportError, Store, build_export, default_target, export, is_url,
                       parse_policy)
from ...review.comments import comments_of
from ...review.errors import DuplicateRequestError
from ...review.status_reasons import readings
from ..model.ports import (AlreadyStoredError, CandidateItem, CandidateNotes, CandidateSummary,
                           CommentItem, ExportSummary, LineageStep, RenderKey, StatusDelta,
                           StoredVerdict, Undone)
from .store_rows import delta, item, reaches, reaching, summary
from .study_store import StudyAdapter


#: Seconds a verdict waits for another process holding the database before the window says so:
#: a reviewer should not stare at a frozen window for the store's batch default of 30 s.
INTERACTIVE_PATIENCE = 3.0


class StoreAdapter:
    """:class:`~fapreview.app.model.ports.StorePort` over :class:`fapreview.review.store.Store`.
    Targets are (candidate id, sample index or None), as the store's ``Target`` is.

    ``store`` is the open store (one connection); ``reader`` the same store as the window's
    reviewer may see it (:meth:`Store.as_reviewer`, or :meth:`Store.as_lead` for the lead view),
    which every reading call goes through, on a file as on a server: what the window shows and
    exports is what the store lets that reviewer see, not what the window chooses to hide."""

    def __init__(self, store: Store) -> None:
        self.store = store
        self.reader = store

    @classmethod
    def open(cls, path: str | os.PathLike[str] | None,
             patience: float = INTERACTIVE_PATIENCE) -> Self:
        """Open a file or a server (a ``postgresql://`` URL); a server out of reach raises
        :class:`~..model.ports.StoreOffline`."""
        with reaching():
            return cls(Store.open(path, patience=patience))

    @staticmethod
    def default_target() -> str | Path:
        """What opens without ``--db``: ``$FAPREVIEW_DB`` (a path or a URL), else the file."""
        return default_target()

    @staticmethod
    def is_server(target: str) -> bool:
        """Whether ``target`` names a server (opening one may wait for the network)."""
        return is_url(target)

    path = property(lambda self: self.store.path, doc="The SQLite file (None on a server).")
    location = property(lambda self: self.store.location, doc="A file's path or a server's URL.")
    role = property(lambda self: self.store.role, doc="The server role (None for a file).")

    @reaches
    def reviewers(self) -> list[str]:
        return self.reader.reviewers()

    @reaches
    def ensure_reviewer(self, name: str) -> str:
        return self.reader.ensure_reviewer(name)

    @reaches
    def add_result(self, result: Result, reviewer: str) -> list[Any]:
        try:
            # the panel's corrected and approved profiles of the word are offered again too
            request_id = self.reader.add_result_once(result, reviewer, remember=True)
        except DuplicateRequestError as err:
            stored = [row.id for row in self.reader.candidates(request_id=err.request_id)]
            raise AlreadyStoredError(str(err), stored) from None
        return [row.id for row in self.reader.candidates(request_id=request_id)]

    @reaches
    def candidates(self) -> list[CandidateSummary]:
        found = self.reader.statuses_since(None)
        return [summary(r, found.seeds.get(r.id, ())) for r in found.rows]

    @reaches
    def candidate_items(self, ids: Any) -> list[CandidateItem]:
        return [item(d) for d in self.reader.candidate_details([int(i) for i in ids])]

    @reaches
    def changes(self, reviewer: str | None, mark: Any) -> StatusDelta:
        return delta(self.reader.statuses_since(mark, reviewer))

    @reaches
    def statuses(self, reviewer: str) -> dict[Target, TargetStatus]:
        return dict(self.reader.statuses(reviewer))

    @reaches
    def data_version(self) -> int:
        return self.reader.data_version()

    @reaches
    def ping(self) -> None:
        self.reader.reviewers()

    @reaches
    def record(self, reviewer: str, target: Target, verdict: Verdict, comment: str | None,
               seconds: float | None, uuid: str | None = None) -> None:
        self.reader.record_verdict(reviewer, target, verdict, comment, seconds,
                                  uuid=uuid)

    @reaches
    def undo_last(self, reviewer: str, uuid: str | None = None) -> Undone | None:
        row = self.reader.undo(reviewer, uuid=uuid)
        if row is None:
            return None
        before = next((v for v in self.reader.history(row.target, reviewer) if v.id == row.undoes),
                      None)
        return Undone(row.target, None if before is None else before.comment)

    @reaches
    def candidate_notes(self, candidate_id: Any, samples: Sequence[Any] = ()) -> CandidateNotes:
        cid = int(candidate_id)
        history = self.reader.history(cid)
        reasons = readings(cid, [int(s) for s in samples], history, parse_policy(None))
        comments = tuple(CommentItem(c.reviewer, c.on, c.verdict, c.text, c.created, c.target,
                                     c.undone) for c in comments_of(history))
        return CandidateNotes(dict(reasons), comments)

    @reaches
    def cached_png(self, key: RenderKey, head: str) -> bytes | None:
        if key.sample_id is None or key.mode != "plain":
            return None
        return self.reader.cached_render(key.sample_id, key.view,
                                        (key.size, key.size), head)

    @reaches
    def cache_png(self, key: RenderKey, head: str, png: bytes) -> None:
        if key.sample_id is None or key.mode != "plain":
            return
        self.reader.cache_render(key.sample_id, key.view, (key.size, key.size),
                                head, png)

    @reaches
    def revise(self, reviewer: str, target: Target, correction: Correction, *,
               samples: int, seed: int | None, sigma_divisor: float) -> Any:
        return self.reader.add_revision(reviewer, target, correction,
                                       samples=samples, seed=seed, sigma_divisor=sigma_divisor).id

    @reaches
    def lineage(self, candidate_id: Any) -> list[LineageStep]:
        return [LineageStep(s.candidate_id, s.parent_id, s.reviewer,
                            s.created if s.is_revision else None, s.reason, s.changes)
                for s in self.reader.lineage(int(candidate_id))]

    @reaches
    def correct_archetype(self, reviewer: str, profile: Profile, correction: Correction) -> str:
        return self.reader.correct_archetype(reviewer, profile, correction).name

    @reaches
    def corrected_profiles(self) -> list[Profile]:
        return [row.profile for row in self.reader.corrected_profiles()]

    @reaches
    def rule_sets(self) -> list[RuleSet]:
        return [row.rule_set for row in self.reader.rule_sets()]

    @reaches
    def export_preview(self, policy: str, animated: bool,
                       player: str = "generic") -> ExportSummary:
        try:
            report = build_export(self.reader, parse_policy(policy), animated,
                                  player=player)  # type: ignore[arg-type]
        except ExportError as err:
            return ExportSummary((), str(err))
        names = tuple(sorted(report.contents))
        profiles, faps = report.profiles, report.fap_files
        return ExportSummary(names,
                             f"{profiles} approved profile(s) and {len(faps)} approved sample(s): "
                             f"{len(faps)} .fap file(s) "
                             f"({'animated' if animated else 'static'}, for {player}), "
                             "profiles.json (loads back as a profile library) and summary.csv")

    @reaches
    def export(self, out_dir: Path, policy: str, animated: bool,
               player: str = "generic") -> ExportSummary:
        report = export(self.reader, out_dir, policy, animated,
                        player=player)  # type: ignore[arg-type]
        return ExportSummary(report.files,
                             f"wrote {len(report.files)} file(s) to {report.out_dir}: "
                             f"{report.profiles} profile(s), {len(report.fap_files)} .fap file(s)")

    def studies(self) -> StudyAdapter:
        """The recognition studies of this database (the study mode, the Results tab), as the
        reviewer may see them."""
        return StudyAdapter(self.reader)

    @reaches
    def next_undo(self, reviewer: str) -> StoredVerdict | None:
        row = self.reader.next_undo(reviewer)
        return None if row is None else StoredVerdict(row.id, row.target, row.verdict, row.comment,
                                                      row.created, row.uuid)

    @reaches
    def read_as(self, reviewer: str | None, lead: bool = False) -> None:
        if reviewer is None:
            self.reader = self.store
        else:
            self.reader = self.store.as_lead(reviewer) if lead else self.store.as_reviewer(reviewer)

    @reaches
    def lead_refusal(self, reviewer: str) -> str | None:
        return self.store.lead_refusal(reviewer)

    @reaches
    def end_lead_view(self, reviewer: str) -> None:
        self.store.record_lead_view(reviewer, False)

    def close(self) -> None:
        self.store.close()
