"""The ARKit and FACS files of a set of expressions: JSON for people and tools, CSV for the rest.

* ``arkit.json``: per expression its 52 ARKit weights (Apple's order), the head's and eyes'
  rotation columns, and what the mapping leaves out (shapes it cannot express, FAPs it does not
  read); the mapping's sources once.
* ``<take>_livelink.csv``: one Live Link Face take per profile (or per ``.fap`` file), one row per
  frame. A frame's weights are its expressions' weights blended by the take's weights, as the
  glTF animation blends their morph targets, so both play the same frames.
* ``facs.json`` and ``facs.csv``: per expression the action units present (intensity 0..1, FACS
  letter A-E, left and right for the lateral ones) and the FAPs no action unit explains.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from typing import Any

from .arkit import arkit_map, arkit_weights, livelink_csv, rotation_columns
from .expressions import Expression, Take
from .facs import AU_NAMES, LEFT_OUT, PENALTY, PRESENT, AuFit, fit_action_units, letter
from .faps import FAPS
from .names import ascii_token, unique_name

ARKIT_FILE, FACS_JSON, FACS_CSV = "arkit.json", "facs.json", "facs.csv"
LIVELINK_SUFFIX = "_livelink.csv"
FACS_COLUMNS = ("expression", "kind", "of", "au", "name", "intensity", "letter", "left", "right")


def fits(expressions: Sequence[Expression]) -> dict[str, AuFit]:
    """The FACS fit of every expression (made once: ARKit's action-unit shapes read it too)."""
    return {e.name: fit_action_units(e.values) for e in expressions}


def arkit_document(expressions: Sequence[Expression], au_fits: Mapping[str, AuFit]) -> dict[str, Any]:
    table = arkit_map()
    read = {s.fap for s in table.shapes if s.fap is not None} | {r.fap for r in table.rotations if r.fap}
    entries = []
    for e in expressions:
        fit = au_fits[e.name]
        unread = {str(f): _unread_reason(f, fit) for f, v in sorted(e.values.items())
                  if v and f not in read and f in fit.unexplained}
        entries.append({"name": e.name, "kind": e.kind, "of": e.of, "weights": arkit_weights(e.values, fit),
                        "rotations": rotation_columns(e.values), "not_expressed": unread})
    return {
        "format": "fapreview-arkit", "version": 1,
        "shapes": list(table.names),
        "mapping": {"sources": dict(table.sources), "note": table.note,
                    "rows": {s.name: {"from": _source_of(s), "source": s.source, "url": s.url}
                             for s in table.shapes},
                    "cannot_express": {s.name: s.cannot for s in table.shapes if s.cannot},
                    "rotations": {r.column: {"fap": r.fap, "sign": r.sign, "unit": "degrees / 180",
                                             "source": r.source, "sign_source": r.sign_source}
                                  for r in table.rotations}},
        "expressions": entries,
    }


def _source_of(shape: Any) -> str:
    if shape.au is not None:
        return f"{shape.au}" + (f" ({shape.side})" if shape.side else "")
    if shape.fap is not None:
        return f"FAP {shape.fap} {'+' if shape.sign > 0 else '-'} / {shape.full:g}"
    return "nothing"


def _unread_reason(fap: int, fit: AuFit) -> str:
    return f"FAP {fap} ({FAPS[fap].name}): {fit.unexplained[fap]}, and no ARKit shape reads it directly"


def livelink_names(takes: Sequence[str]) -> list[str]:
    """The Live Link Face file of each take (by name), distinct: ``depressed-0_livelink.csv``."""
    stems: list[str] = []
    for take in takes:
        stems.append(unique_name(ascii_token(take), set(stems)))
    return [stem + LIVELINK_SUFFIX for stem in stems]


def planned_files(formats: Sequence[str], take_names: Sequence[str], glb_name: str) -> list[str]:
    """The names of the files ``formats`` write for takes of these names (what the app previews)."""
    out: list[str] = []
    if "gltf" in formats:
        out.append(glb_name)
    if "arkit" in formats:
        out += [ARKIT_FILE, *livelink_names(take_names)]
    if "facs" in formats:
        out += [FACS_JSON, FACS_CSV]
    return out


def livelink_files(expressions: Sequence[Expression], takes: Sequence[Take], au_fits: Mapping[str, AuFit]
                   ) -> dict[str, str]:
    """One Live Link Face CSV per take: file name -> text."""
    by_name = {e.name: e for e in expressions}
    weights = {e.name: arkit_weights(e.values, au_fits[e.name]) for e in expressions}
    rotations = {e.name: rotation_columns(e.values) for e in expressions}
    zero_w = dict.fromkeys(arkit_map().names, 0.0)
    zero_r = dict.fromkeys((r.column for r in arkit_map().rotations), 0.0)
    out: dict[str, str] = {}
    for take, file in zip(takes, livelink_names([t.name for t in takes]), strict=True):
        rows = []
        for frame in take.frames:
            w, r = dict(zero_w), dict(zero_r)
            for name, k in frame.items():
                if name not in by_name:
                    raise KeyError(f"take {take.name} plays {name}, which is not among the expressions")
                for s, v in weights[name].items():
                    w[s] += k * v
                for c, v in rotations[name].items():
                    r[c] += k * v
            rows.append((w, r))
        out[file] = livelink_csv(rows, take.fps)
    return out


def facs_entries(expressions: Sequence[Expression], au_fits: Mapping[str, AuFit]) -> list[dict[str, Any]]:
    entries = []
    for e in expressions:
        fit = au_fits[e.name]
        aus = []
        for au, value in fit.intensities.items():
            if value < PRESENT:
                continue
            entry: dict[str, Any] = {"au": au, "name": AU_NAMES.get(au, ""), "intensity": round(value, 4),
                                     "letter": letter(value)}
            if au in fit.sides:
                entry["left"], entry["right"] = (round(v, 4) for v in fit.sides[au])
            aus.append(entry)
        entries.append({"name": e.name, "kind": e.kind, "of": e.of, "action_units": aus,
                        "unexplained": {str(f): f"{FAPS[f].name}: {why}" for f, why in fit.unexplained.items()},
                        "residual": {str(f): round(v, 2) for f, v in fit.residual.items() if abs(v) >= 0.5}})
    return entries


def facs_document(expressions: Sequence[Expression], au_fits: Mapping[str, AuFit]) -> dict[str, Any]:
    return {
        "format": "fapreview-facs", "version": 1,
        "method": {
            "library": "Greta (isir/greta 48345c53) aulibrary.xml: the FAP values of each action unit "
                       "at full intensity, read in reverse",
            "fit": f"relaxed non-negative lasso (cost {PENALTY:g} per unit of intensity, FAP differences "
                   "in units of their practical ranges), then bounded least squares of the action units "
                   "it chose; intensities 0..1, lateral action units per side of the face",
            "intensity": f"1.0 is Greta's full intensity; letters A-E are fifths of 0..1 (a fapreview "
                         f"reading, FACS defines them by appearance); below {PRESENT:g}: absent",
            "left_out": dict(LEFT_OUT),
        },
        "expressions": facs_entries(expressions, au_fits),
    }


def facs_csv(expressions: Sequence[Expression], au_fits: Mapping[str, AuFit]) -> str:
    """One row per expression and action unit present (an expression with none has one row
    with an empty ``au``)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=FACS_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for entry in facs_entries(expressions, au_fits):
        base = {"expression": entry["name"], "kind": entry["kind"], "of": entry["of"] or ""}
        for au in entry["action_units"] or [{}]:
            writer.writerow({**base, "au": au.get("au", ""), "name": au.get("name", ""),
                             "intensity": au.get("intensity", ""), "letter": au.get("letter", ""),
                             "left": au.get("left", ""), "right": au.get("right", "")})
    return buf.getvalue()
