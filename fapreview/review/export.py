"""Export what the experts approved: one `.fap` per approved sample, written for a player target
(:mod:`fapreview.core.players`: generic, xface, greta), a JSON profile set that loads back as a
library, and a CSV summary with the reviewers' comments.

"The final profiles are those that are approved by experts" (the paper, section 5), so nothing
unapproved leaves the database. An export is all or nothing: every file is written into a fresh
hidden folder beside the destination and the folder is renamed into place at the end, so a full
disk or a crash leaves the destination as it was. Output depends only on the database content
(sorted, canonical JSON, no export time), so exporting the same database twice gives the same bytes.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..core.csvtext import dict_csv_text
from ..core.datafile import dumps, loads, read_text
from ..core.errors import FapreviewError
from ..core.animation import DEFAULT_FPS
from ..core.fapfile import format_expression
from ..core.generate import Options, rules_record
from ..core.ruleset import FROM_OPTIONS
from ..core.jsonio import trace_to_dict
from ..core.library import FORMAT as LIBRARY_FORMAT
from ..core.library import parse_library
from ..core.players import Player, check_player, check_player_fps
from ..core.profile import ranges_to_dict
from .comments import summary_comments
from .errors import ExportError
from .export_names import request_names, sample_file
from .export_checks import exportable
from .folder_write import PART, check_folder, write_failure, write_folder, write_in_place
from .policies import parse_policy
from .policy import Policy
from .records import CandidateDetail, LineageRow, SampleRow, VerdictRow
from .revisions import lineage_dicts
from .store import Store
from .study.provenance import study_provenance

PROFILES_FILE = "profiles.json"
#: The key of ``profiles.json`` that lists the samples approved alone (their candidate is not
#: approved): each has its file's provenance, and no library loads them as profiles.
APPROVED_SAMPLES = "approved_samples"
SUMMARY_FILE = "summary.csv"
#: What an earlier export may hold (with the engines' files that ``fapreview.engines`` adds: a
#: ``.glb``, ``arkit.json``, Live Link Face takes, ``facs.json`` and ``facs.csv``); a destination
#: holding anything else is not ours to replace.
_OURS = re.compile(r"^[A-Za-z0-9_.+-]+\.fap$|^profiles\.json$|^summary\.csv$|^[A-Za-z0-9_.+-]+\.glb$"
                   r"|^arkit\.json$|^[A-Za-z0-9_.+-]+_livelink\.csv$|^facs\.(json|csv)$")

CSV_COLUMNS = (
    "file", "label", "activation", "evaluation", "pair", "profiles", "candidate", "candidate_key",
    "sample", "seed", "candidate_status", "sample_status", "candidate_approvals",
    "candidate_rejections", "sample_approvals", "sample_rejections", "reviewers", "profile_id",
    "revision_of", "comments",
)
#: How the files move: (animated, fps, onset, apex, offset).
Motion = tuple[bool, int, float, float, float]


@dataclass(frozen=True)
class ExportReport:
    """One export, before or after it is written: its files in memory (name -> bytes), how many
    approved profiles and which `.fap` files they make, under which policy; ``out_dir`` once
    written. The app previews the same object that :func:`export` then writes."""

    contents: Mapping[str, bytes]
    policy: str
    profiles: int
    fap_files: tuple[str, ...]
    out_dir: Path | None = None
    #: What was left out or changed, each naming its candidate or verdict (a row stored by an
    #: earlier fapreview beyond today's bounds, or unreadable): the rest is exported all the same.
    warnings: tuple[str, ...] = ()

    @property
    def files(self) -> tuple[str, ...]:
        return (*self.fap_files, PROFILES_FILE, SUMMARY_FILE)


def export(store: Store, out_dir: str | os.PathLike[str], policy: Policy | str | None = None,
           animated: bool = False, fps: int = DEFAULT_FPS, onset: float = 0.5, apex: float = 1.0,
           offset: float = 0.5, player: Player = "generic") -> ExportReport:
    """Write the approved profiles and samples of ``store`` under ``policy`` into ``out_dir``.

    ``out_dir`` must be new, empty, or an earlier export (which is then replaced as a whole).
    An empty folder is filled in place (:func:`.folder_write.write_in_place`: it may be a mount point).
    ``animated`` writes onset-apex-offset sequences instead of single frames; ``player`` is the
    target the `.fap` files are written for (generic, xface, greta).
    """
    check_folder(Path(out_dir))  # before the work: a loop or a pipe is no folder to be
    report = build_export(store, parse_policy(policy), animated, fps, onset, apex, offset, player)
    return replace(report, out_dir=write_export(out_dir, report.contents))


def write_export(out_dir: str | os.PathLike[str], contents: Mapping[str, bytes]) -> Path:
    """Write an export's files (name -> bytes, ``profiles.json`` among them) into ``out_dir``: a
    new or empty folder, or an earlier export replaced as a whole; all of them or none."""
    out = Path(out_dir)
    _check_destination(out)
    if out.is_dir() and not any(p for p in out.iterdir() if not PART.match(p.name)):
        try:
            write_in_place(out, contents, PROFILES_FILE)
        except OSError as err:
            raise write_failure(out, err) from None
    else:
        write_folder(out, contents)
    return out


def build_export(store: Store, policy: Policy, animated: bool = False, fps: int = DEFAULT_FPS,
                 onset: float = 0.5, apex: float = 1.0, offset: float = 0.5,
                 player: Player = "generic") -> ExportReport:
    """The export of what ``store`` approves under ``policy``, in memory, not written yet; what
    it had to leave out is in its ``warnings``."""
    try:
        check_player_fps(check_player(player), fps)
        # the motion is the same for every file: a length no file can hold stops the export
        # here rather than leaving out each candidate in turn with the same warning
        format_expression("motion", {}, animated, fps, onset, apex, offset, player=player)
    except FapreviewError as err:
        raise ExportError(f"nothing was exported: {err}").answered_by(*err.remedies) from None
    details, warnings = exportable(store, policy)
    chains = store.lineages(d.row.id for d in details)
    names = request_names(details)
    figures = store.studies.figures()  # what recognition studies found, for the provenance
    online = store.studies.figures(group="online")
    motion: Motion = (animated, fps, onset, apex, offset)
    files: dict[str, bytes] = {}
    profiles: list[dict[str, Any]] = []
    rows: list[dict[str, Any]] = []
    alone: list[dict[str, Any]] = []  # approved samples of candidates that are not approved
    next_index: dict[str, int] = {}
    for detail in details:
        approved_samples = [s for s in detail.samples if s.status == "approved"]
        if detail.row.status != "approved" and not approved_samples:
            continue
        label = detail.request.request.label.token
        try:
            own_files: dict[str, bytes] = {}
            sample_files = _fap_files(detail, approved_samples, names, (motion, player), own_files)
        except ExportError as err:
            warnings.append(f"{err}; it is not exported")
            continue
        files.update(own_files)
        chain = chains[detail.row.id]
        tested = study_provenance(detail, figures, online)
        if detail.row.status == "approved":
            index = next_index.get(label, 0)
            next_index[label] = index + 1
            profiles.append(_profile_entry(detail, label, index, f"{label}-{index}", policy,
                                           sample_files, chain, tested))
            entry_ids = {s.index: f"{label}-{index}" for s in approved_samples}
        else:  # samples approved on their own: the file's provenance, but no profile
            entries = [_sample_entry(detail, s, sample_files[s.index], policy, chain, tested)
                       for s in approved_samples]
            alone += entries
            entry_ids = {s.index: e["id"] for s, e in zip(approved_samples, entries, strict=True)}
        rows += [_csv_row(detail, s, label, sample_files[s.index], entry_ids[s.index], chain)
                 for s in approved_samples]
    fap_names = list(files)
    if not profiles and not fap_names:
        counts = {s: sum(1 for d in details if d.row.status == s) for s in ("pending", "rejected")}
        raise ExportError(
            f"nothing is approved under the {policy.name} policy ({counts['pending']} pending, "
            f"{counts['rejected']} rejected candidates); nothing was exported"
        )
    files[SUMMARY_FILE] = _csv_text(rows).encode("utf-8")
    # last: the largest, and the marker of a whole export
    files[PROFILES_FILE] = _library_text(store, policy, (motion, player), profiles,
                                         alone).encode("utf-8")
    return ExportReport(MappingProxyType(files), policy.name, len(profiles), tuple(fap_names),
                        warnings=tuple(warnings))


# --------------------------------------------------------------------------------- contents


def _fap_files(detail: CandidateDetail, samples: list[SampleRow], names: Mapping[int, str],
               target: tuple[Motion, Player], files: dict[str, bytes]) -> dict[int, str]:
    """One `.fap` per approved sample, added to ``files``; sample index -> its file name."""
    motion, player = target
    out: dict[int, str] = {}
    for sample in samples:
        name = sample_file(detail, sample, names)
        try:
            text = format_expression(name.removesuffix(".fap"), sample.sample.values, *motion,
                                     player=player)
        except FapreviewError as err:
            raise ExportError(f"candidate {detail.row.id} ({detail.row.key}), sample "
                              f"{sample.index + 1}: cannot write its .fap file: {err}") from None
        out[sample.index] = name
        files[name] = text.encode("ascii")
    return out


def _library_text(store: Store, policy: Policy, target: tuple[Motion, Player],
                  profiles: list[dict[str, Any]], alone: list[dict[str, Any]]) -> str:
    """``profiles.json``, checked to load back as a library, which is its promise; the samples
    approved alone (``alone``) are listed apart, under ``approved_samples``, which a library
    does not load: their ranges were not approved."""
    (animated, fps, onset, apex, offset), player = target
    library = {
        "format": LIBRARY_FORMAT,
        "version": 1,
        "export": {"tool": "fapreview", "policy": policy.name, "animated": animated, "fps": fps,
                   **({"onset": onset, "apex": apex, "offset": offset} if animated else {}),
                   "player": player, "schema": store.db.schema_version},
        "profiles": profiles,
        **({APPROVED_SAMPLES: alone} if alone else {}),
    }
    text = dumps(library)
    if profiles:
        try:
            parse_library(text, PROFILES_FILE)
        except FapreviewError as err:
            raise ExportError(f"the exported profile set would not load as a library: {err}") from None
    return text


def _verdict_dict(v: VerdictRow) -> dict[str, Any]:
    # the machine form (12/0, the index), as in every profiles.json made before people's
    # numbering reached the command line: the file's bytes and meaning are kept
    return {"reviewer": v.reviewer, "target": v.target.key, "verdict": v.verdict,
            "comment": v.comment, "seconds": v.seconds, "at": v.created}


def _tally_dict(t: Any) -> dict[str, int]:
    return {"approvals": t.approvals, "rejections": t.rejections, "skips": t.skips}


def _provenance(detail: CandidateDetail, kind: str, source: str, chain: list[LineageRow],
                tested: dict[str, Any] | None) -> dict[str, Any]:
    """Where a candidate's numbers came from: the one record every exported file carries, in
    its profile's entry or in its own (a sample approved alone); a revision's also holds its
    whole lineage, from the rules' candidate through each correction."""
    row, req, profile = detail.row, detail.request, detail.candidate.profile
    provenance: dict[str, Any] = {
        "kind": kind,
        "source": source,
        "from": list(profile.provenance.get("from", [])),
        "generated": dict(profile.provenance),
        "candidate": {"store_id": row.id, "key": row.key, "name": profile.name,
                      "pair": list(row.pair), "profiles": list(row.profiles)},
        "request": req.request.as_dict(),
        "options": req.request.options.as_dict(),
        # the rule set of the request (a profile the correction memory offered says so in
        # "generated"), also for requests stored before sets were named
        "rules": _rules_of(req.request.options),
        "context": dict(req.context),
        "lexicon_digest": req.lexicon_digest,
        "library_digest": req.library_digest,
        "trace": trace_to_dict(detail.candidate.trace),
    }
    if len(chain) > 1:
        provenance["lineage"] = lineage_dicts(chain)
    if tested is not None:
        provenance["study"] = tested
    return provenance


def _review_dict(detail: CandidateDetail, policy: Policy) -> dict[str, Any]:
    row = detail.row
    return {"policy": policy.name, "status": row.status, "own_status": row.own_status,
            "tally": _tally_dict(row.tally),
            "verdicts": [_verdict_dict(v) for v in detail.current]}


def _profile_entry(detail: CandidateDetail, label: str, index: int, profile_id: str,
                   policy: Policy, sample_files: Mapping[int, str], chain: list[LineageRow],
                   tested: dict[str, Any] | None) -> dict[str, Any]:
    """One approved profile, with its provenance and the files of its approved samples."""
    return {
        "id": profile_id,
        "archetype": label,
        "index": index,
        "faps": ranges_to_dict(detail.candidate.profile.faps),
        "provenance": _provenance(
            detail, "approved", f"approved by experts in fapreview review ({policy.name} policy)",
            chain, tested),
        "review": _review_dict(detail, policy),
        "samples": [
            {"index": s.index, "seed": s.sample.seed, "values": s.sample.as_dict()["values"],
             "status": s.status, "file": sample_files.get(s.index)}
            for s in detail.samples
        ],
    }


def _sample_entry(detail: CandidateDetail, sample: SampleRow, file: str, policy: Policy,
                  chain: list[LineageRow], tested: dict[str, Any] | None) -> dict[str, Any]:
    """A sample approved on its own whose candidate is not approved: its file's provenance (the
    candidate's, with its ranges as generated, which were not approved) in an entry of its
    own, named as its file is."""
    row = detail.row
    return {
        "id": file.removesuffix(".fap"),
        "file": file,
        "sample": {"index": sample.index, "seed": sample.sample.seed,
                   "values": sample.sample.as_dict()["values"], "status": sample.status,
                   "tally": _tally_dict(sample.tally)},
        "candidate_ranges": ranges_to_dict(detail.candidate.profile.faps),
        "provenance": _provenance(
            detail, "approved sample",
            f"a sample approved by experts in fapreview review ({policy.name} policy) whose "
            f"candidate {row.id} ({row.key}) is {row.status}: the values are approved, the "
            "candidate's ranges are not", chain, tested),
        "review": _review_dict(detail, policy),
    }


def _rules_of(options: Options) -> dict[str, Any]:
    """Which rule set made a request's candidates, as its options say; a request an earlier
    fapreview stored beyond today's bounds names its options' set without a digest (no set of
    today's holds its numbers), and why."""
    try:
        return rules_record(options.rule_set, None)
    except FapreviewError as err:
        return {"name": FROM_OPTIONS, "digest": None, "why": str(err)}


def _csv_row(detail: CandidateDetail, sample: SampleRow, label: str, file: str,
             profile_id: str, chain: list[LineageRow]) -> dict[str, Any]:
    row, req = detail.row, detail.request
    reviewers = sorted({v.reviewer for v in detail.current
                        if v.target in (row.target, sample.target)})
    return {
        "file": file, "label": label,
        "activation": "" if req.activation is None else f"{req.activation:g}",
        "evaluation": "" if req.evaluation is None else f"{req.evaluation:g}",
        "pair": "+".join(row.pair), "profiles": "+".join(str(k) for k in row.profiles),
        "candidate": row.id, "candidate_key": row.key, "sample": sample.index + 1,
        "seed": sample.sample.seed,
        "candidate_status": row.status, "sample_status": sample.status,
        "candidate_approvals": row.tally.approvals, "candidate_rejections": row.tally.rejections,
        "sample_approvals": sample.tally.approvals, "sample_rejections": sample.tally.rejections,
        "reviewers": " ".join(reviewers), "profile_id": profile_id,
        "revision_of": "" if chain[-1].parent_id is None else chain[-1].parent_id,
        "comments": summary_comments(detail, sample),
    }


def _csv_text(rows: list[dict[str, Any]]) -> str:
    return dict_csv_text(CSV_COLUMNS, rows)  # a comment "=..." is text to a spreadsheet


# ----------------------------------------------------------------------------------- writing


def _check_destination(out: Path) -> None:
    """Replace only what is ours: a new or empty folder, or an earlier export."""
    check_folder(out)
    if not out.exists():
        return
    if not out.is_dir():
        raise ExportError(f"{out} exists and is not a folder; choose another -o")
    foreign = sorted(p.name for p in out.iterdir()
                     if not (p.is_file() and (_OURS.match(p.name) or PART.match(p.name))))
    marker = out / PROFILES_FILE
    if not foreign and any(p for p in out.iterdir() if not PART.match(p.name)):
        try:
            data = loads(read_text(marker, "export marker", ExportError), str(marker), ExportError)
            ours = isinstance(data, dict) and isinstance(data.get("export"), dict) \
                and data["export"].get("tool") == "fapreview"
        except ExportError:
            ours = False
        if not ours:
            foreign = [PROFILES_FILE if marker.exists() else "(no profiles.json from fapreview)"]
    if foreign:
        raise ExportError(
            f"{out} holds files that are not a fapreview export ({', '.join(foreign[:3])}"
            f"{', ...' if len(foreign) > 3 else ''}); export into a new or empty folder"
        )
