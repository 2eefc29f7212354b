"""MPEG-4 feature points of a head asset: where each one sits on the mesh and how it was chosen.

The points are data (``feature_points.json`` beside the mesh) rather than code so that a
laboratory can bring its own head; this module only reads and checks them, because a point naming
a vertex the mesh does not have would otherwise surface as an index error deep in a render.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..core.faps import FAPS, FAPU_POINTS
from ..core.paths import open_regular, path_problem
from .errors import MeshError

#: The FAPs that raise each brow's inner, middle and outer point (raise_l_i/m/o_eyebrow, and the
#: right side's); their feature points, read from the FAP table, are the brow's points.
BROW_FAPS = {"left": (31, 33, 35), "right": (32, 34, 36)}


def brow_points(side: str) -> tuple[str, str, str]:
    """The (inner, middle, outer) feature points of one brow ("left" or "right"), as the FAP table
    names them (4.1, 4.3, 4.5 on the left): the one place the brows' points are defined."""
    inner, middle, outer = (FAPS[f].feature_point for f in BROW_FAPS[side])
    return inner, middle, outer


@dataclass(frozen=True)
class FeaturePoint:
    """One feature point: a skin vertex (``vertex``), or a free point (pupils, 7.1) on ``mesh``."""

    name: str
    position: tuple[float, float, float]
    vertex: int | None
    mesh: str | None
    how: str
    uncertain: bool


def _fp_key(name: str) -> tuple[int, int]:
    a, b = name.split(".")
    return int(a), int(b)


def parse_feature_points(doc: Mapping, n_vertices: int, vertices: np.ndarray,
                         where: str) -> Mapping[str, FeaturePoint]:
    """Check and convert the ``feature_points`` table of a head's JSON document.

    A vertex index must exist in the mesh; where a position is also given it must agree with
    the vertex (so that a file written for another mesh is caught, not rendered wrong).
    """
    table = doc.get("feature_points")
    if not isinstance(table, Mapping) or not table:
        raise MeshError(f"{where}: no 'feature_points' table")
    out: dict[str, FeaturePoint] = {}
    for name, rec in table.items():
        try:
            _fp_key(name)
        except ValueError:
            raise MeshError(f"{where}: {name!r} is not a feature point name like '2.1'") from None
        if not isinstance(rec, Mapping):
            raise MeshError(f"{where}: feature point {name} is not an object")
        vertex = rec.get("vertex")
        if vertex is not None:
            if not isinstance(vertex, int) or isinstance(vertex, bool):
                raise MeshError(f"{where}: feature point {name}: vertex {vertex!r} is not an integer")
            if not 0 <= vertex < n_vertices:
                raise MeshError(f"{where}: feature point {name} names vertex {vertex}, but the mesh "
                                f"has vertices 0-{n_vertices - 1} only")
            position = tuple(float(c) for c in vertices[vertex])
            given = rec.get("position")
            if given is not None and np.linalg.norm(np.subtract(given, position)) > 1e-4:
                raise MeshError(f"{where}: feature point {name}: vertex {vertex} is at "
                                f"{_fmt(position)}, not at the recorded {_fmt(given)} "
                                "(a feature-point file made for another mesh?)")
        else:
            point = rec.get("point")
            if not (isinstance(point, list) and len(point) == 3):
                raise MeshError(f"{where}: feature point {name} has neither a vertex nor a point")
            position = tuple(float(c) for c in point)
        if not all(math.isfinite(c) for c in position):
            raise MeshError(f"{where}: feature point {name} is not a finite point")
        out[name] = FeaturePoint(name=name, position=position, vertex=vertex,  # type: ignore[arg-type]
                                 mesh=rec.get("mesh"), how=str(rec.get("how", "")),
                                 uncertain=bool(rec.get("uncertain", False)))
    missing = [fp for fp in FAPU_POINTS if fp not in out]
    if missing:
        raise MeshError(f"{where}: FAPU need feature points {', '.join(missing)}, which are missing")
    return MappingProxyType(dict(sorted(out.items(), key=lambda kv: _fp_key(kv[0]))))


def read_document(path: Path) -> dict:
    """The head's JSON document, with a clear message when it is missing, no regular file (a
    named pipe would block the reader) or not JSON."""
    if not path.exists() and not path.is_symlink():
        raise MeshError(f"{path}: feature-point file missing")
    problem = path_problem(path)
    if problem is not None:
        raise MeshError(f"{path} {problem}")
    try:
        with open_regular(path) as fh:
            text = fh.read().decode("utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise MeshError(f"{path}: cannot read the feature-point file ({err})") from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as err:
        raise MeshError(f"{path}: not valid JSON ({err.msg}, line {err.lineno})") from None
    if not isinstance(doc, dict):
        raise MeshError(f"{path}: expected a JSON object")
    return doc


def _fmt(p) -> str:
    return "(" + ", ".join(f"{float(c):.4f}" for c in p) + ")"
