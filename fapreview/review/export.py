"""Export what the experts approved: one `.fap` per approved sample, a JSON profile set that loads
back as a library (``--library FILE``), and a CSV summary.

"The final profiles are those that are approved by experts" (the paper, section 5), so nothing
unapproved leaves the database. An export is all or nothing: every file is written into a fresh
hidden folder beside the destination and the folder is renamed into place at the end, so a full
disk or a crash leaves the destination as it was. Output depends only on the database content
(sorted, canonical JSON, no export time), so exporting the same database twice gives the same bytes.
"""

from __future__ import annotations

import csv
import errno
import io
import json
import os
import re
import secrets
import shutil
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..core.datafile import dumps
from ..core.errors import FapreviewError
from ..core.fapfile import DEFAULT_FPS, file_token, format_expression
from ..core.jsonio import trace_to_dict
from ..core.library import FORMAT as LIBRARY_FORMAT
from ..core.library import parse_library
from ..core.profile import ranges_to_dict
from .errors import ExportError
from .policy import Policy, parse_policy
from .records import CandidateDetail, SampleRow, VerdictRow
from .store import Store
from .study.provenance import study_provenance

PROFILES_FILE = "profiles.json"
SUMMARY_FILE = "summary.csv"
#: What an earlier export may hold; a destination holding anything else is not ours to replace.
_OURS = re.compile(r"^[A-Za-z0-9_.+-]+\.fap$|^profiles\.json$|^summary\.csv$")
_NO_SPACE = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG}

CSV_COLUMNS = (
    "file", "label", "activation", "evaluation", "pair", "profiles", "candidate", "candidate_key",
    "sample", "seed", "candidate_status", "sample_status", "candidate_approvals",
    "candidate_rejections", "sample_approvals", "sample_rejections", "reviewers", "profile_id",
)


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

    @property
    def files(self) -> tuple[str, ...]:
        return (*self.fap_files, PROFILES_FILE, SUMMARY_FILE)


def export(store: Store, out_dir: str | os.PathLike[str], policy: Policy | str | None = None,
           animated: bool = False, fps: int = DEFAULT_FPS, onset: float = 0.5, apex: float = 1.0,
           offset: float = 0.5) -> ExportReport:
    """Write the approved profiles and samples of ``store`` under ``policy`` into ``out_dir``.

    ``out_dir`` must be new, empty, or an earlier export (which is then replaced as a whole).
    ``animated`` writes onset-apex-offset sequences instead of single frames.
    """
    out = Path(out_dir)
    report = build_export(store, parse_policy(policy), animated, fps, onset, apex, offset)
    _check_destination(out)
    _write_all(out, report.contents)
    return replace(report, out_dir=out)


def build_export(store: Store, policy: Policy, animated: bool = False, fps: int = DEFAULT_FPS,
                 onset: float = 0.5, apex: float = 1.0, offset: float = 0.5) -> ExportReport:
    """The export of what ``store`` approves under ``policy``, in memory, not written yet."""
    details = store.candidate_details(policy=policy)
    figures = store.studies.figures()  # what recognition studies found, for the provenance
    motion = (animated, fps, onset, apex, offset)
    files: dict[str, bytes] = {}
    profiles: list[dict[str, Any]] = []
    rows: list[dict[str, Any]] = []
    next_index: dict[str, int] = {}
    for detail in details:
        approved_samples = [s for s in detail.samples if s.status == "approved"]
        if detail.row.status != "approved" and not approved_samples:
            continue
        label = detail.request.request.label.token
        sample_files = _fap_files(detail, approved_samples, label, motion, files)
        profile_id = ""
        if detail.row.status == "approved":
            index = next_index.get(label, 0)
            next_index[label] = index + 1
            profile_id = f"{label}-{index}"
            profiles.append(_profile_entry(detail, label, index, profile_id, policy, sample_files))
            tested = study_provenance(detail, figures)
            if tested is not None:
                profiles[-1]["provenance"]["study"] = tested
        rows += [_csv_row(detail, s, label, sample_files[s.index], profile_id) for s in approved_samples]
    fap_names = list(files)
    if not profiles and not fap_names:
        counts = {s: sum(1 for d in details if d.row.status == s) for s in ("pending", "rejected")}
        raise ExportError(
            f"nothing is approved under the {policy.name} policy ({counts['pending']} pending, "
            f"{counts['rejected']} rejected candidates); nothing was exported"
        )
    files[SUMMARY_FILE] = _csv_text(rows).encode("utf-8")
    # last: the largest, and the marker of a whole export
    files[PROFILES_FILE] = _library_text(store, policy, motion, profiles).encode("utf-8")
    return ExportReport(MappingProxyType(files), policy.name, len(profiles), tuple(fap_names))


# --------------------------------------------------------------------------------- contents


def _fap_files(detail: CandidateDetail, samples: list[SampleRow], label: str,
               motion: tuple[bool, int, float, float, float], files: dict[str, bytes]
               ) -> dict[int, str]:
    """One `.fap` per approved sample, added to ``files``; sample index -> its file name."""
    names: dict[int, str] = {}
    for sample in samples:
        stem = f"{_slug(label)}_c{detail.row.id}_s{sample.index}"
        try:
            text = format_expression(stem, sample.sample.values, *motion)
        except FapreviewError as err:
            raise ExportError(f"candidate {sample.target}: cannot write its .fap file: {err}") from None
        names[sample.index] = f"{stem}.fap"
        files[names[sample.index]] = text.encode("ascii")
    return names


def _library_text(store: Store, policy: Policy, motion: tuple[bool, int, float, float, float],
                  profiles: list[dict[str, Any]]) -> str:
    """``profiles.json``, checked to load back as a library, which is its promise."""
    animated, fps, onset, apex, offset = motion
    library = {
        "format": LIBRARY_FORMAT,
        "version": 1,
        "export": {"tool": "fapreview", "policy": policy.name, "animated": animated, "fps": fps,
                   **({"onset": onset, "apex": apex, "offset": offset} if animated else {}),
                   "schema": store.db.schema_version},
        "profiles": profiles,
    }
    text = dumps(library)
    if profiles:
        try:
            parse_library(text, PROFILES_FILE)
        except FapreviewError as err:
            raise ExportError(f"the exported profile set would not load as a library: {err}") from None
    return text


def _slug(text: str) -> str:
    return file_token(text).lstrip(".") or "profile"


def _verdict_dict(v: VerdictRow) -> dict[str, Any]:
    return {"reviewer": v.reviewer, "target": str(v.target), "verdict": v.verdict,
            "comment": v.comment, "seconds": v.seconds, "at": v.created}


def _tally_dict(t: Any) -> dict[str, int]:
    return {"approvals": t.approvals, "rejections": t.rejections, "skips": t.skips}


def _profile_entry(detail: CandidateDetail, label: str, index: int, profile_id: str,
                   policy: Policy, sample_files: Mapping[int, str]) -> dict[str, Any]:
    row, req, profile = detail.row, detail.request, detail.candidate.profile
    return {
        "id": profile_id,
        "archetype": label,
        "index": index,
        "faps": ranges_to_dict(profile.faps),
        "provenance": {
            "kind": "approved",
            "source": f"approved by experts in fapreview review ({policy.name} policy)",
            "from": list(profile.provenance.get("from", [])),
            "generated": dict(profile.provenance),
            "candidate": {"store_id": row.id, "key": row.key, "name": profile.name,
                          "pair": list(row.pair), "profiles": list(row.profiles)},
            "request": req.request.as_dict(),
            "options": req.request.options.as_dict(),
            "context": dict(req.context),
            "lexicon_digest": req.lexicon_digest,
            "library_digest": req.library_digest,
            "trace": trace_to_dict(detail.candidate.trace),
        },
        "review": {
            "policy": policy.name,
            "status": row.status,
            "own_status": row.own_status,
            "tally": _tally_dict(row.tally),
            "verdicts": [_verdict_dict(v) for v in detail.current],
        },
        "samples": [
            {"index": s.index, "seed": s.sample.seed, "values": s.sample.as_dict()["values"],
             "status": s.status, "file": sample_files.get(s.index)}
            for s in detail.samples
        ],
    }


def _csv_row(detail: CandidateDetail, sample: SampleRow, label: str, file: str,
             profile_id: str) -> dict[str, Any]:
    row, req = detail.row, detail.request
    reviewers = sorted({v.reviewer for v in detail.current
                        if v.target in (row.target, sample.target)})
    return {
        "file": file, "label": label,
        "activation": "" if req.activation is None else f"{req.activation:g}",
        "evaluation": "" if req.evaluation is None else f"{req.evaluation:g}",
        "pair": "+".join(row.pair), "profiles": "+".join(str(k) for k in row.profiles),
        "candidate": row.id, "candidate_key": row.key, "sample": sample.index,
        "seed": sample.sample.seed,
        "candidate_status": row.status, "sample_status": sample.status,
        "candidate_approvals": row.tally.approvals, "candidate_rejections": row.tally.rejections,
        "sample_approvals": sample.tally.approvals, "sample_rejections": sample.tally.rejections,
        "reviewers": " ".join(reviewers), "profile_id": profile_id,
    }


def _csv_text(rows: list[dict[str, Any]]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()


# ----------------------------------------------------------------------------------- writing


def _check_destination(out: Path) -> None:
    """Replace only what is ours: a new or empty folder, or an earlier export."""
    if not out.exists():
        return
    if not out.is_dir():
        raise ExportError(f"{out} exists and is not a folder; choose another -o")
    foreign = sorted(p.name for p in out.iterdir() if not (p.is_file() and _OURS.match(p.name)))
    marker = out / PROFILES_FILE
    if not foreign and any(out.iterdir()):
        try:
            data = json.loads(marker.read_text("utf-8"))
            ours = isinstance(data, dict) and data.get("export", {}).get("tool") == "fapreview"
        except (OSError, ValueError, AttributeError):
            ours = False
        if not ours:
            foreign = [PROFILES_FILE if marker.exists() else "(no profiles.json from fapreview)"]
    if foreign:
        raise ExportError(
            f"{out} holds files that are not a fapreview export ({', '.join(foreign[:3])}"
            f"{', ...' if len(foreign) > 3 else ''}); export into a new or empty folder"
        )


def _write_all(out: Path, files: Mapping[str, bytes]) -> None:
    parent = out.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise _failure(out, err) from None
    tmp = parent / f".{out.name}.export-{os.getpid()}-{secrets.token_hex(4)}"
    old: Path | None = None
    try:
        os.mkdir(tmp)
        for name in sorted(files):
            _write_file(tmp / name, files[name])
        _fsync_dir(tmp)
        if out.exists():
            old = parent / f".{out.name}.old-{os.getpid()}-{secrets.token_hex(4)}"
            os.rename(out, old)
        try:
            os.rename(tmp, out)
        except OSError:
            if old is not None:
                os.rename(old, out)
                old = None
            raise
        _fsync_dir(parent)
    except OSError as err:
        shutil.rmtree(tmp, ignore_errors=True)
        raise _failure(out, err) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _write_file(path: Path, data: bytes) -> None:
    with open(path, "xb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _failure(out: Path, err: OSError) -> ExportError:
    if err.errno in _NO_SPACE:
        return ExportError(
            f"export to {out} failed: no space left for it ({err.strerror}); "
            "nothing was written, free some space and export again"
        )
    where = f" ({err.filename})" if err.filename else ""
    return ExportError(f"export to {out} failed: {err.strerror or err}{where}; nothing was written")
