"""Loading and checking a head asset: skin mesh, eyeballs, per-vertex maps, feature points, FAPU0.

A head is a directory holding ``head.npz`` (arrays), ``feature_points.json`` (points, pivots,
provenance) and optionally ``eye_texture.png``; ``meshes/build_head.py`` writes the default one
from MakeHuman's CC0 head. Everything is checked here, once, so that later layers can trust the
arrays (shapes, index ranges, finite values) and a broken asset fails with a message naming the
file instead of a crash inside OpenGL.
"""

from __future__ import annotations

import functools
import os
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..core.errors import FapreviewError
from ..core.faps import Fapu0, fapu0_from_points
from .errors import MeshError
from .featurepoints import FeaturePoint, parse_feature_points, read_document

#: The committed MakeHuman head (``meshes/makehuman`` at the top of the repository).
DEFAULT_MESH_DIR = Path(__file__).resolve().parents[2] / "meshes" / "makehuman"
#: Environment variable that points fapreview at another head directory.
MESH_ENV = "FAPREVIEW_MESH"


@dataclass(frozen=True, eq=False)
class Eyeball:
    """A rigid eyeball: triangles with texture coordinates, rotated about ``centre``."""

    side: str
    vertices: np.ndarray  # (n, 3) float
    faces: np.ndarray  # (m, 3) int
    uv: np.ndarray | None  # (n, 2) float
    centre: np.ndarray  # (3,) float


@dataclass(frozen=True, eq=False)
class Head:
    """A loaded, checked head. Arrays are read-only so that nobody edits the neutral face;
    compared and hashed by identity (one object per loaded directory)."""

    path: Path
    vertices: np.ndarray  # (n, 3) float64, neutral skin
    faces: np.ndarray  # (m, 3) int32
    colors: np.ndarray  # (n, 4) uint8, skin / lips / brows / dark mouth interior
    eyes: Mapping[str, Eyeball]
    eye_texture: Path | None
    maps: Mapping[str, np.ndarray]  # optional per-vertex maps: jaw, lid_upper_left, ...
    points: Mapping[str, FeaturePoint]
    pivots: Mapping[str, np.ndarray]  # jaw, eye_left, eye_right, 7.1
    fapu0: Fapu0
    document: Mapping = field(repr=False)

    @property
    def n_vertices(self) -> int:
        return len(self.vertices)

    def point(self, name: str) -> np.ndarray:
        """A feature point's neutral position."""
        try:
            return np.asarray(self.points[name].position)
        except KeyError:
            raise MeshError(f"{self.path}: this head has no feature point {name}") from None


def resolve_mesh_dir(mesh_dir: str | os.PathLike | None = None) -> Path:
    """The head directory to use: the argument, else ``$FAPREVIEW_MESH``, else the default head."""
    if mesh_dir is None:
        mesh_dir = os.environ.get(MESH_ENV) or DEFAULT_MESH_DIR
    return Path(mesh_dir).expanduser().resolve()


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


def _array(z: Mapping[str, np.ndarray], key: str, where: Path, shape: tuple, kind: str) -> np.ndarray:
    if key not in z:
        raise MeshError(f"{where}: array {key!r} missing")
    a = np.asarray(z[key])
    if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape)):
        raise MeshError(f"{where}: array {key!r} has shape {a.shape}, expected {shape}")
    if kind == "f":
        a = a.astype(np.float64)
        if not np.all(np.isfinite(a)):
            raise MeshError(f"{where}: array {key!r} holds NaN or infinite values")
    elif kind == "i":
        if not np.issubdtype(a.dtype, np.integer):
            raise MeshError(f"{where}: array {key!r} must hold integers")
        a = a.astype(np.int32)
    return _readonly(a)


@functools.lru_cache(maxsize=4)
def _load(path: Path) -> Head:
    if not path.is_dir():
        raise MeshError(f"{path}: head directory not found (a head is a directory with head.npz and "
                        "feature_points.json)")
    npz = path / "head.npz"
    if not npz.is_file():
        raise MeshError(f"{npz}: head mesh missing")
    try:
        with np.load(npz, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as err:
        raise MeshError(f"{npz}: not a readable head mesh ({err})") from None
    v = _array(arrays, "vertices", npz, (None, 3), "f")
    f = _array(arrays, "faces", npz, (None, 3), "i")
    n = len(v)
    if n < 4 or len(f) == 0:
        raise MeshError(f"{npz}: the mesh is empty")
    if f.min() < 0 or f.max() >= n:
        raise MeshError(f"{npz}: faces index vertices outside 0-{n - 1}")
    if "colors" in arrays:
        colors = _array(arrays, "colors", npz, (n, 4), "")
        colors = _readonly(colors.astype(np.uint8))
    else:
        colors = _readonly(np.tile(np.array([150, 112, 86, 255], np.uint8), (n, 1)))
    maps = {}
    for key in arrays:
        if key.startswith("map_"):
            a = np.asarray(arrays[key])
            if a.shape != (n,):
                raise MeshError(f"{npz}: per-vertex map {key!r} has shape {a.shape}, expected ({n},)")
            a = a.astype(np.float64)
            if not np.all(np.isfinite(a)):
                raise MeshError(f"{npz}: per-vertex map {key!r} holds NaN or infinite values")
            maps[key[4:]] = _readonly(a)
    eyes = {}
    for side in ("left", "right"):
        if f"eye_{side}_vertices" not in arrays:
            continue
        ev = _array(arrays, f"eye_{side}_vertices", npz, (None, 3), "f")
        ef = _array(arrays, f"eye_{side}_faces", npz, (None, 3), "i")
        if ef.min() < 0 or ef.max() >= len(ev):
            raise MeshError(f"{npz}: eye_{side}_faces index vertices outside the eyeball")
        uv = (_array(arrays, f"eye_{side}_uv", npz, (len(ev), 2), "f")
              if f"eye_{side}_uv" in arrays else None)
        centre = _array(arrays, f"eye_{side}_centre", npz, (3,), "f")
        eyes[side] = Eyeball(side, ev, ef, uv, centre)

    doc = read_document(path / "feature_points.json")
    where = str(path / "feature_points.json")
    points = parse_feature_points(doc, n, v, where)
    try:
        fapu0 = fapu0_from_points({k: p.position for k, p in points.items()})
    except FapreviewError as err:
        raise MeshError(f"{where}: {err}") from None
    pivots: dict[str, np.ndarray] = {}
    piv = doc.get("pivots", {})
    if isinstance(piv.get("jaw"), Mapping) and "joint" in piv["jaw"]:
        pivots["jaw"] = _readonly(np.asarray(piv["jaw"]["joint"], float))
    for side, eye in eyes.items():
        pivots[f"eye_{side}"] = eye.centre
    if "7.1" in points:
        pivots["7.1"] = _readonly(np.asarray(points["7.1"].position))
    texture = path / "eye_texture.png"
    return Head(path=path, vertices=v, faces=f, colors=colors, eyes=MappingProxyType(eyes),
                eye_texture=texture if texture.is_file() else None, maps=MappingProxyType(maps),
                points=points, pivots=MappingProxyType(pivots), fapu0=fapu0,
                document=MappingProxyType(doc))


def load_head(mesh_dir: str | os.PathLike | None = None) -> Head:
    """Load and check a head directory (cached per directory: loading twice costs nothing)."""
    return _load(resolve_mesh_dir(mesh_dir))


def head_info(head: Head) -> dict:
    """What ``fapreview mesh info`` shows: sizes, FAPU0 in model units and millimetres, points."""
    source = head.document.get("source", {})
    return {
        "path": str(head.path),
        "vertices": head.n_vertices,
        "triangles": int(len(head.faces)),
        "eyeballs": sorted(head.eyes),
        "fapu0": head.fapu0.as_dict(),
        "feature_points": len(head.points),
        "uncertain_points": [k for k, p in head.points.items() if p.uncertain],
        "licence": source.get("licence", "unknown"),
    }
