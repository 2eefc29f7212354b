"""The files of each engine format, from expressions and takes (:mod:`fapreview.core.expressions`).

``gltf``: one ``.glb`` of the head with a morph target per expression (:mod:`fapreview.face.gltf`),
and with ``animated`` one animation per take; ``arkit``: ``arkit.json`` and one Live Link Face CSV
per take; ``facs``: ``facs.json`` and ``facs.csv``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..core.datafile import dumps
from ..core.engine_files import (ARKIT_FILE, FACS_CSV, FACS_JSON, arkit_document, facs_csv, facs_document, fits,
                                 livelink_files)
from ..core.errors import FapreviewError
from ..core.expressions import Expression, Take

#: The formats, each with what it writes (for help texts and the app).
FORMATS: Mapping[str, str] = {
    "gltf": "a .glb of the head with one morph target per expression (three.js, Blender, Unity, Unreal)",
    "arkit": "ARKit's 52 blendshape weights (arkit.json) and a Live Link Face CSV per take",
    "facs": "FACS action units with intensities A-E (facs.json, facs.csv)",
}


@dataclass(frozen=True)
class EngineFiles:
    """Name -> bytes of every file made, and per morph target what the face drew otherwise than
    asked (the renderer's own warnings for those values)."""

    contents: Mapping[str, bytes]
    drawn_as: Mapping[str, tuple[str, ...]]


def check_formats(formats: Sequence[str]) -> tuple[str, ...]:
    """The formats asked for, each once, in a fixed order; an unknown one is refused."""
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise FapreviewError(f"unknown format {unknown[0]!r}: use {', '.join(FORMATS)}")
    return tuple(f for f in FORMATS if f in formats)


def engine_files(expressions: Sequence[Expression], takes: Sequence[Take], formats: Sequence[str], *,
                 glb_name: str, animated: bool, extras: Mapping[str, Any], mesh_dir: str | None = None
                 ) -> EngineFiles:
    """Every file of ``formats`` for ``expressions`` (``takes`` play them)."""
    formats = check_formats(formats)
    out: dict[str, bytes] = {}
    drawn: dict[str, tuple[str, ...]] = {}
    au_fits = fits(expressions) if ("arkit" in formats or "facs" in formats) else {}
    if "gltf" in formats:
        glb = _glb(expressions, takes if animated else (), extras, mesh_dir)
        out[glb_name] = glb.data
        drawn = {k: v for k, v in glb.notes.items() if v}
    if "arkit" in formats:
        out[ARKIT_FILE] = dumps(arkit_document(expressions, au_fits)).encode("utf-8")
        out.update({name: text.encode("utf-8") for name, text in livelink_files(expressions, takes, au_fits).items()})
    if "facs" in formats:
        out[FACS_JSON] = dumps(facs_document(expressions, au_fits)).encode("utf-8")
        out[FACS_CSV] = facs_csv(expressions, au_fits).encode("utf-8")
    return EngineFiles(out, drawn)


def _glb(expressions: Sequence[Expression], takes: Sequence[Take], extras: Mapping[str, Any],
         mesh_dir: str | None):
    from ..face.gltf import MorphTarget, WeightClip, build_head_glb
    from ..face.mesh import load_head
    from ..face.rig import build_rig

    targets = [MorphTarget(e.name, e.values, {"kind": e.kind, **({"of": e.of} if e.of else {}),
                                              **_json_safe(e.provenance)}) for e in expressions]
    clips = [WeightClip(t.name, t.times, {n: t.weights(n) for n in {k for f in t.frames for k in f}},
                        {"fps": t.fps, "frames": len(t.frames)}) for t in takes]
    return build_head_glb(build_rig(load_head(mesh_dir)), targets, clips, extras)


def _json_safe(data: Mapping[str, Any]) -> dict[str, Any]:
    """Provenance as plain JSON (tuples made lists, keys made text), as the file's extras hold it."""
    return json.loads(dumps(dict(data)))
