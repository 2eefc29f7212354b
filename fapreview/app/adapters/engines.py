"""The engine port over the store and the face (:mod:`fapreview.engines`): the export dialog's glTF,
ARKit and FACS files. The only adapter that composes the store with the face; no Qt here."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from ...engines.export import DEFAULT_TIMING, export_engines, planned_engine_files
from ...engines.files import FORMATS
from ...review import ExportError, Store
from ..model.ports import ExportSummary
from .store import StoreAdapter
from .store_rows import reaches


class EngineAdapter:
    """:class:`~fapreview.app.model.ports.EnginePort` over a :class:`Store`, with the head of
    ``mesh_dir`` (the app's ``--mesh``)."""

    def __init__(self, store: Store, mesh_dir: str | None = None) -> None:
        self.store = store
        self.mesh_dir = mesh_dir

    @classmethod
    def over(cls, port: StoreAdapter, mesh_dir: str | None = None) -> EngineAdapter:
        return cls(port.reader, mesh_dir)  # what the window's reviewer may see

    @property
    def formats(self) -> Mapping[str, str]:
        return FORMATS

    @reaches
    def export_preview(self, policy: str, animated: bool, player: str, formats: Sequence[str],
                       each_sample: bool) -> ExportSummary:
        try:
            plan = planned_engine_files(self.store, policy, formats, animated, player)  # type: ignore[arg-type]
        except ExportError as err:
            return ExportSummary((), str(err))
        if not plan.engine_files:
            return ExportSummary((), f"no profile is approved under the {plan.report.policy} policy: "
                                     f"the {', '.join(formats)} files hold approved profiles")
        samples = " and each approved sample" if each_sample else ""
        return ExportSummary(tuple(sorted(plan.files)),
                             f"{plan.report.profiles} approved profile(s){samples}, with the store's export "
                             f"({len(plan.report.fap_files)} .fap file(s), profiles.json, summary.csv) and "
                             + ", ".join(plan.engine_files))

    @reaches
    def export(self, out_dir: Path, policy: str, animated: bool, player: str, formats: Sequence[str],
               each_sample: bool) -> ExportSummary:
        done = export_engines(self.store, out_dir, policy, formats, DEFAULT_TIMING, animated,
                              player, each_sample, self.mesh_dir)  # type: ignore[arg-type]
        drawn = sum(1 for notes in done.drawn_as.values() if notes)
        return ExportSummary(done.files, f"wrote {len(done.files)} file(s) to {done.out_dir}: "
                                         f"{done.report.profiles} profile(s), {', '.join(done.engine_files)}"
                             + (f"; {drawn} expression(s) drawn within what the head can show, as their "
                                "renders are" if drawn else ""))
