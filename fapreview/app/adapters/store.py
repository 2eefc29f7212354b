"""The store port over the real review store: the only module of the app that knows the store's
classes. No SQL here (the store does that) and no Qt, so the model's tests run on a real database
with Qt absent; this module only converts the store's typed rows into the model's plain types.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ...core.correction import Correction
from ...core.errors import FapreviewError
from ...core.generate import Result
from ...review import ExportError, Store, build_export, export, parse_policy
from ...review import Target as StoreTarget
from .study_store import StudyAdapter
from ..model.ports import (CandidateItem, ExportSummary, LineageStep, RenderKey, SampleItem,
                           Target, TargetStatus, Verdict)

#: Said when the store of this build has no revisions yet (they come with the store's next step).
NO_REVISIONS = "saving revisions needs the store's revisions (not in this build)"


def _store_target(target: Target) -> StoreTarget:
    return StoreTarget(int(target[0]), None if target[1] is None else int(target[1]))


#: Seconds a verdict waits for another process holding the database before the window says so:
#: a reviewer should not stare at a frozen window for the store's batch default of 30 s.
INTERACTIVE_PATIENCE = 3.0


class StoreAdapter:
    """:class:`~fapreview.app.model.ports.StorePort` over :class:`fapreview.review.store.Store`.
    Targets are (candidate id, sample index or None), as the store's ``Target`` is."""

    def __init__(self, store: Store) -> None:
        self.store = store

    @classmethod
    def open(cls, path: str | os.PathLike[str] | None,
             patience: float = INTERACTIVE_PATIENCE) -> StoreAdapter:
        return cls(Store.open(path, patience=patience))

    @property
    def path(self) -> Path:
        return self.store.path

    def reviewers(self) -> list[str]:
        return self.store.reviewers()

    def ensure_reviewer(self, name: str) -> None:
        self.store.ensure_reviewer(name)

    def add_result(self, result: Result, reviewer: str) -> list[Any]:
        request_id = self.store.add_result(result, reviewer)
        return [row.id for row in self.store.candidates(request_id=request_id)]

    def candidates(self) -> list[CandidateItem]:
        items = []
        for d in self.store.candidate_details(policy=None):
            samples = tuple(SampleItem(s.index, s.index, s.sample.seed, s.sample.values)
                            for s in d.samples)
            parents = d.candidate.profile.provenance.get("from") or ()
            items.append(CandidateItem(d.row.id, d.row.label, d.row.key, d.candidate.faps,
                                       d.candidate.trace, samples, tuple(d.candidate.pair),
                                       tuple(str(p) for p in parents)))
        return items

    def statuses(self, reviewer: str) -> dict[Target, TargetStatus]:
        return {(t.candidate_id, t.sample_index): TargetStatus(st.mine, st.status)
                for t, st in self.store.statuses(reviewer).items()}

    def data_version(self) -> int:
        return self.store.data_version()

    def record(self, reviewer: str, target: Target, verdict: Verdict, comment: str | None,
               seconds: float | None) -> None:
        self.store.record_verdict(reviewer, _store_target(target), verdict, comment, seconds)

    def undo(self, reviewer: str) -> Target | None:
        row = self.store.undo(reviewer)
        return None if row is None else (row.target.candidate_id, row.target.sample_index)

    def cached_png(self, key: RenderKey, head: str) -> bytes | None:
        if key.sample_id is None or key.mode != "plain":
            return None
        return self.store.cached_render(_store_target(key.sample_id), key.view,
                                        (key.size, key.size), head)

    def cache_png(self, key: RenderKey, head: str, png: bytes) -> None:
        if key.sample_id is None or key.mode != "plain":
            return
        self.store.cache_render(_store_target(key.sample_id), key.view, (key.size, key.size),
                                head, png)

    def _revisions(self, name: str) -> Any:
        """The store's method ``name`` for revisions; a clear refusal while it has none."""
        method = getattr(self.store, name, None)
        if method is None:
            raise FapreviewError(NO_REVISIONS)
        return method

    def revise(self, reviewer: str, target: Target, correction: Correction, *,
               samples: int, seed: int | None, sigma_divisor: float) -> Any:
        add = self._revisions("add_revision")
        new = add(reviewer, _store_target(target), correction, samples=samples, seed=seed,
                  sigma_divisor=sigma_divisor)
        return getattr(new, "id", new)

    def lineage(self, candidate_id: Any) -> list[LineageStep]:
        steps = self._revisions("lineage")(int(candidate_id))
        return [LineageStep(s.candidate_id, getattr(s, "parent_id", None),
                            getattr(s, "reviewer", None),
                            None if getattr(s, "time", None) is None else str(s.time),
                            getattr(s, "reason", None), tuple(getattr(s, "changes", ())))
                for s in steps]

    def correct_archetype(self, reviewer: str, profile_name: str,
                          correction: Correction) -> str:
        return str(self._revisions("correct_archetype")(reviewer, profile_name, correction))

    def export_preview(self, policy: str, animated: bool) -> ExportSummary:
        try:
            report = build_export(self.store, parse_policy(policy), animated)
        except ExportError as err:
            return ExportSummary((), str(err))
        names = tuple(sorted(report.contents))
        profiles, faps = report.profiles, report.fap_files
        return ExportSummary(names,
                             f"{profiles} approved profile(s) and {len(faps)} approved sample(s): "
                             f"{len(faps)} .fap file(s) "
                             f"({'animated' if animated else 'static'}), profiles.json "
                             f"(loads back with --library) and summary.csv")

    def export(self, out_dir: Path, policy: str, animated: bool) -> ExportSummary:
        report = export(self.store, out_dir, policy, animated)
        return ExportSummary(report.files,
                             f"wrote {len(report.files)} file(s) to {report.out_dir}: "
                             f"{report.profiles} profile(s), {len(report.fap_files)} .fap file(s)")

    def studies(self) -> StudyAdapter:
        """The recognition studies of this database (the study mode, the Results tab)."""
        return StudyAdapter(self.store)

    def close(self) -> None:
        self.store.close()
