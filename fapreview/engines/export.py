"""The store's export with the engines' files: what the experts approved, in glTF, ARKit and FACS.

The approved set is the store's own export (:func:`fapreview.review.export.build_export`: the same
policy, the same rights, the same warnings), so every engine file holds exactly the profiles of
``profiles.json``, under the same names (``depressed-0``), with the same provenance. The folder
always holds that export (``.fap`` files, ``profiles.json``, ``summary.csv``); each format adds its
files, and the whole folder is written at once or not at all, as the export is.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..core.animation import Timing
from ..core.datafile import loads
from ..core.errors import FapreviewError
from ..core.expressions import from_profiles, profile_takes
from ..core.players import Player
from ..review.errors import ExportError
from ..review.export import PROFILES_FILE, ExportReport, build_export, write_export
from ..review.policies import parse_policy
from ..review.policy import Policy
from ..review.store import Store
from .files import check_formats, engine_files

#: The glTF file of an export.
GLB_FILE = "approved.glb"


@dataclass(frozen=True)
class EngineExport:
    """The store's export (``report``) and the engines' files added to it."""

    report: ExportReport
    engine_files: tuple[str, ...]
    formats: tuple[str, ...]
    #: morph target -> what the face drew otherwise than asked
    drawn_as: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    out_dir: Path | None = None

    @property
    def contents(self) -> Mapping[str, bytes]:
        return self.report.contents

    @property
    def files(self) -> tuple[str, ...]:
        return (*self.report.files, *self.engine_files)


#: The export's default timing (25 fps; 0.5, 1 and 0.5 s), as ``export``'s options give it.
DEFAULT_TIMING = Timing()


def _store_export(store: Store, policy: Policy, timing: Timing, animated: bool, player: Player) -> ExportReport:
    return build_export(store, policy, animated, timing.fps, timing.onset, timing.apex, timing.offset, player)


def build_engine_export(store: Store, policy: Policy | str | None, formats: Sequence[str],
                        timing: Timing = DEFAULT_TIMING, animated: bool = False, player: Player = "generic",
                        each_sample: bool = False, mesh_dir: str | None = None) -> EngineExport:
    """The export of what ``store`` approves under ``policy``, with the files of ``formats``, in
    memory: every take at ``timing``, the glTF animations with ``animated``. ``each_sample`` adds
    every approved sample of an approved profile."""
    formats = check_formats(formats)
    pol = parse_policy(policy)
    report = _store_export(store, pol, timing, animated, player)
    if not formats:
        return EngineExport(report, (), formats)
    doc = loads(report.contents[PROFILES_FILE].decode("utf-8"), PROFILES_FILE, ExportError)
    if not doc.get("profiles"):
        raise ExportError(f"no profile is approved under the {pol.name} policy (only samples are): "
                          f"the {', '.join(formats)} files hold approved profiles; nothing was exported")
    try:
        expressions = from_profiles(doc, PROFILES_FILE, samples=each_sample)
        made = engine_files(expressions, profile_takes(expressions, timing), formats, glb_name=GLB_FILE,
                            animated=animated, mesh_dir=mesh_dir,
                            extras={"export": doc.get("export", {}), "source": "approved by experts in "
                                    f"fapreview review ({pol.name} policy)"})
    except FapreviewError as err:
        raise ExportError(f"nothing was exported: {err}").answered_by(*err.remedies) from None
    contents = {**report.contents, **made.contents}
    full = ExportReport(contents, report.policy, report.profiles, report.fap_files, warnings=report.warnings)
    return EngineExport(full, tuple(made.contents), formats, made.drawn_as)


def planned_engine_files(store: Store, policy: Policy | str | None, formats: Sequence[str],
                         animated: bool = False, player: Player = "generic") -> EngineExport:
    """What :func:`build_engine_export` would write, without building the engines' files (the
    face is not deformed): the store's export, and the names of the files ``formats`` add."""
    from ..core.engine_files import planned_files

    formats = check_formats(formats)
    report = _store_export(store, parse_policy(policy), DEFAULT_TIMING, animated, player)
    doc = loads(report.contents[PROFILES_FILE].decode("utf-8"), PROFILES_FILE, ExportError)
    names = [str(p.get("id")) for p in doc.get("profiles") or []]
    return EngineExport(report, tuple(planned_files(formats, names, GLB_FILE)) if names else (), formats)


def export_engines(store: Store, out_dir: str | os.PathLike[str], policy: Policy | str | None,
                   formats: Sequence[str], timing: Timing = DEFAULT_TIMING, animated: bool = False,
                   player: Player = "generic", each_sample: bool = False, mesh_dir: str | None = None
                   ) -> EngineExport:
    """Write :func:`build_engine_export`'s files into ``out_dir`` (as the store's export writes)."""
    built = build_engine_export(store, policy, formats, timing, animated, player, each_sample, mesh_dir)
    out = write_export(out_dir, built.contents)
    return EngineExport(built.report, built.engine_files, built.formats, built.drawn_as, out)
