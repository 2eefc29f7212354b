"""Corrected profiles of the archetype library (``migrations/0005``): an expert corrects a library
profile (the paper's sadness-0, whose negative eyelid FAPs open the eyes) in the same editor as a
candidate, and the store keeps the profile as it was, the new ranges, who, when, why and the
diff, append-only. Each row is a library profile (``ROOT.rN``, an emotion of its own on the
corrected archetype's place on the wheel) that the app adds to its library and that
:func:`write_library` exports as a file ``--library`` and ``--add-library`` load.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from ..core.correction import Correction, CorrectionError
from ..core.datafile import dumps
from ..core.fapfile import write_text_atomic
from ..core.errors import FapreviewError
from ..core.library import FORMAT as LIBRARY_FORMAT
from ..core.library import parse_library, profile_to_dict
from ..core.paths import output_problem
from ..core.profile import Profile, ranges_to_dict
from ..core.revision import changes_from_list, changes_to_list, corrected_profile, parent_record
from .engine.base import Tx
from .errors import ExportError, StoreError
from .records import ProfileRevisionRow
from .verdicts import reviewer_id

_COLUMNS = ("SELECT r.id, p.name, r.created, r.parent_name, r.parent, r.faps, r.reason, r.changes,"
            " r.uuid, r.correction FROM profile_revisions r JOIN reviewers p ON p.id = r.reviewer_id")


def add(tx: Tx, name: str, parent: Profile, correction: Correction, uid: str,
        created: str) -> ProfileRevisionRow:
    """Store ``name``'s correction of the library profile ``parent``; the corrected profile. The
    same correction sent again (its UUID stored already) gives back the first one's row."""
    if not isinstance(parent, Profile) or not isinstance(correction, Correction):
        raise StoreError("a library correction takes the core's Profile and Correction")
    again = _stored(tx, uid, name, parent.name, correction)
    if again is not None:
        return again
    if correction.values:
        raise CorrectionError(f"{parent.name} is a library profile, which has no sample: its "
                              "values cannot be edited; set its ranges (--set) instead")
    revised = correction.revise(parent, parent.name, {}, None)
    row = tx.execute(
        "INSERT INTO profile_revisions (reviewer_id, created, parent_name, parent, faps, reason,"
        " correction, changes, uuid) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)"
        " ON CONFLICT (uuid) DO NOTHING RETURNING id",
        (reviewer_id(tx, name), created, parent.name, dumps(parent_record(parent), None),
         dumps(ranges_to_dict(revised.profile.faps), None), correction.reason,
         dumps(correction.as_dict(), None), dumps(changes_to_list(revised.changes), None), uid),
    ).fetchone()
    if row is None:  # stored by another connection meanwhile, under the same UUID
        stored = _stored(tx, uid, name, parent.name, correction)
        assert stored is not None
        return stored
    return rows(tx, int(row[0]))[0]


def _stored(tx: Tx, uid: str, name: str, parent: str,
            correction: Correction) -> ProfileRevisionRow | None:
    found = tx.rows(_COLUMNS + " WHERE r.uuid = ?", (uid,))
    if not found:
        return None
    rid, who, _, parent_name, *_, asked = found[0]
    if (who, parent_name, asked) != (name, parent, dumps(correction.as_dict(), None)):
        raise StoreError(f"the correction id {uid} is already used by profile revision #{rid} "
                         f"({who}'s of {parent_name}); make a new UUID for every correction")
    return _row(found[0])


def rows(tx: Tx, only: int | None = None) -> list[ProfileRevisionRow]:
    """The corrected profiles in id order (or only row ``only``)."""
    where, args = ("", ()) if only is None else (" WHERE r.id = ?", (only,))
    return [_row(r) for r in tx.rows(_COLUMNS + where + " ORDER BY r.id", args)]


def _row(r: Any) -> ProfileRevisionRow:
    rid, who, created, parent_name, parent, faps, reason, changes, uid, _ = r
    try:
        diff = changes_from_list(json.loads(changes))
        profile = corrected_profile(int(rid), json.loads(parent), json.loads(faps), (who, created),
                                    reason, diff)
    except (FapreviewError, ValueError, KeyError, TypeError) as err:
        raise StoreError(f"the stored profile revision #{rid} cannot be read: {err}") from None
    return ProfileRevisionRow(int(rid), who, created, parent_name, reason, diff, profile, uid)


# ------------------------------------------------------------------------------------ export


def library_text(profiles: list[ProfileRevisionRow], schema: int) -> str:
    """The corrected profiles as a library file, checked to load back as one."""
    if not profiles:
        raise ExportError("no profile of the library has been corrected in this review; nothing "
                          "was written")
    text = dumps({"format": LIBRARY_FORMAT, "version": 1,
                  "export": {"tool": "fapreview", "what": "corrected library profiles",
                             "schema": schema},
                  "profiles": [profile_to_dict(r.profile) for r in profiles]})
    try:
        parse_library(text, "the corrected profiles")
    except FapreviewError as err:
        raise ExportError(f"the corrected profiles would not load as a library: {err}") from None
    return text


def write_library(text: str, out: str | os.PathLike[str]) -> Path:
    """Write ``text`` to ``out`` whole or not at all (a temporary file beside it, renamed into
    place), replacing only an earlier export of corrected profiles."""
    path = Path(out)
    problem = output_problem(path)
    if problem is not None:
        raise ExportError(f"{path} {problem}; choose another -o")
    if path.exists() and not _ours(path):
        raise ExportError(f"{path} exists and is not an export of corrected profiles; choose "
                          "another -o")
    try:
        write_text_atomic(path, text, "utf-8")
    except OSError as err:
        raise ExportError(f"cannot write {path}: {err.strerror or err}; nothing was written") from None
    return path


def _ours(path: Path) -> bool:
    try:
        data = json.loads(path.read_text("utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and isinstance(data.get("export"), dict) \
        and data["export"].get("what") == "corrected library profiles"
