"""Everything about a head that does not depend on the FAP values, computed once per head.

Why a rig: a review session renders hundreds of samples of the same head, so the zones, masks,
weights, directions and guards are folded into one sparse (3n, k) matrix and a few arrays here,
and a pose (``pose.py``) costs one matrix-vector product plus a few 3x3 rotations.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import scipy.sparse as sp

from ..core.faps import FAPS, LOW_LEVEL
from ..core.values import FapValues, as_dict
from .falloff import smoothstep
from .guards import EyeGuard, OrderGuard, eye_guards, order_guards
from .mesh import Head
from .regions import jaw_map, masks
from .tongue import TongueRig, tongue_weights
from .mesh import vertex_normals
from .weights import (blend_family, brow_weights, cheek_bulge, cheek_weights, eye_slide_directions, lid_directions,
                      lid_raise_weights, squeeze_weights, zone_weights)
from .zones import (CANNOT_SHOW, EYE_ROTATIONS, EYE_THRUST, HEAD_ROTATIONS, JAW_ROTATION, JAW_TRANSLATIONS,
                    CHEEK_EXCESS, CHEEK_KNEE, LID_FOLLOWS_EXCESS, TONGUE, ZONES)


@dataclass(frozen=True, eq=False)
class Rig:
    """Everything precomputed for one head; ``weights`` is (3n, k) sparse, column j = FAP ``columns[j]``."""

    head: Head
    weights: sp.csr_matrix
    columns: tuple[int, ...]
    column_of: Mapping[int, int]
    negative_column_of: Mapping[int, int]  # FAP -> column used for its negative values
    excess_column_of: Mapping[int, tuple[int, int]]  # FAP -> (column, knee): the part beyond the knee
    units: np.ndarray  # (k,) model units per FAP value of each column
    jaw: np.ndarray | None  # (n,) jaw weight
    head_weight: np.ndarray  # (n,) how much of the head rotation each skin vertex takes
    supported: frozenset[int]
    unsupported: Mapping[int, str]
    normal_matrix: sp.csr_matrix  # (n, m) vertex <- face incidence, for normals
    edge_matrices: tuple[sp.csr_matrix, sp.csr_matrix]  # (m, n): edges v1 - v0 and v2 - v0 per face
    eye_guard: Mapping[str, EyeGuard]
    order_guards: tuple[OrderGuard, ...] = ()
    tongue: TongueRig | None = None


@functools.lru_cache(maxsize=4)
def build_rig(head: Head) -> Rig:
    """Precompute the sparse influence matrix and rigid-part weights of a head (cached per head)."""
    mk = masks(head)
    unsupported: dict[int, str] = dict(CANNOT_SHOW)
    per_fap, negative = _skin_weights(head, mk, unsupported)
    ens = head.fapu0.ENS0 / 1024
    excess: dict[int, np.ndarray] = {fap: cheek_weights(head, ZONES[fap], LID_FOLLOWS_EXCESS, CHEEK_EXCESS * ens)
              for fap in (41, 42) if fap in per_fap}
    directions = _directions(head, per_fap)
    jaw = _jaw(head, per_fap, directions, unsupported)
    weights, cols, neg_cols, ex_cols = _weight_matrix(head.n_vertices, per_fap, negative, excess, directions)
    _rigid_parts_missing(head, unsupported)
    normal_matrix, edges = _normal_operators(head)
    return Rig(head=head, weights=weights, columns=tuple(cols),
               column_of=MappingProxyType({c: i for i, c in enumerate(cols)
                                           if i not in neg_cols.values() and i not in ex_cols.values()}),
               negative_column_of=MappingProxyType(neg_cols),
               excess_column_of=MappingProxyType({f: (j, CHEEK_KNEE) for f, j in ex_cols.items()}),
               units=np.array([head.fapu0.unit(c) for c in cols]),
               jaw=jaw, head_weight=_head_weight(head),
               supported=frozenset(f for f in LOW_LEVEL if f not in unsupported),
               unsupported=MappingProxyType(unsupported), normal_matrix=normal_matrix, edge_matrices=edges,
               eye_guard=MappingProxyType(eye_guards(head)), order_guards=order_guards(head, mk),
               tongue=tongue_weights(head.tongue.vertices, head.tongue.s) if head.tongue is not None else None)


def unsupported_faps(values: FapValues, head: Head | None = None) -> dict[int, str]:
    """The FAPs in ``values`` (non-zero) that this head cannot show, each with the reason; without
    a head, those no head of this kind can show."""
    vals = as_dict(values)
    table = build_rig(head).unsupported if head is not None else CANNOT_SHOW
    return {f: table[f] for f in sorted(vals) if vals[f] != 0 and f in table}


def _skin_weights(head: Head, mk: dict[str, np.ndarray], unsupported: dict[int, str]
                  ) -> tuple[dict[int, np.ndarray], dict[int, np.ndarray]]:
    """Per skin FAP its weight per vertex, and the separate weights of FAPs whose negative values
    move other skin; FAPs whose feature point the head lacks go to ``unsupported``."""
    per_fap: dict[int, np.ndarray] = {}
    raw: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    brows = {side: brow_weights(head, side) for side in ("left", "right")}
    for fap, zone in ZONES.items():
        if zone.fp not in head.points:
            unsupported[fap] = f"feature point {zone.fp} is not on this head"
            continue
        brow = brows[zone.mask[5:]] if zone.kind == "brow" else None
        if brow is not None:
            per_fap[fap] = brow[zone.fp]
        elif zone.kind == "cheek":
            per_fap[fap] = cheek_weights(head, zone, lift=CHEEK_KNEE * head.fapu0.ENS0 / 1024)
        elif zone.kind == "squeeze":
            per_fap[fap] = squeeze_weights(head, zone, mk)
        else:
            raw[fap] = zone_weights(head, zone, mk)
    families: dict[str, list[int]] = {}
    for fap, zone in ZONES.items():
        if fap in raw:
            if zone.family:
                families.setdefault(zone.family, []).append(fap)
            else:
                per_fap[fap] = raw[fap][0]
    for members in families.values():
        per_fap.update(zip(members, blend_family([raw[f] for f in members]), strict=True))
    return per_fap, _upper_lids(head, mk, per_fap)


def _upper_lids(head: Head, mk: dict[str, np.ndarray], per_fap: dict[int, np.ndarray]) -> dict[int, np.ndarray]:
    """Where the head has MakeHuman's eye-closure unit, it is the upper lids' zone (in
    ``per_fap``), and raising a lid gets a zone of its own (returned)."""
    negative: dict[int, np.ndarray] = {}
    for fap, side in ((19, "left"), (20, "right")):
        key = f"lid_upper_{side}"
        if fap in per_fap and key in head.maps:
            raw = np.asarray(head.maps[key]) * mk[key] * _still_canthi(head, side)
            w = _smoothed(head, raw) * (raw > 0)  # no wider than MakeHuman's unit
            fp = head.points[ZONES[fap].fp].vertex
            per_fap[fap] = w / w[fp] if fp is not None and w[fp] > 0 else w
            raise_map = lid_raise_weights(head, side, np.asarray(head.maps[key]), mk[key])
            if raise_map is not None:
                negative[fap] = raise_map
    return negative


def _smoothed(head: Head, w: np.ndarray, rounds: int = 3) -> np.ndarray:
    """A per-vertex map averaged with its neighbours' a few times: MakeHuman's closure unit moves
    some vertices of the lid's inner side far less than their neighbours on its front, which
    folds the skin at the inner canthus when the lid closes."""
    f = head.faces
    n = head.n_vertices
    adj = sp.csr_matrix((np.ones(6 * len(f)), (np.r_[f[:, 0], f[:, 1], f[:, 2], f[:, 1], f[:, 2], f[:, 0]],
                                               np.r_[f[:, 1], f[:, 2], f[:, 0], f[:, 0], f[:, 1], f[:, 2]])),
                        shape=(n, n))
    adj.data[:] = 1.0
    deg = np.asarray(adj.sum(1)).ravel()
    for _ in range(rounds):
        w = 0.5 * w + 0.5 * (adj @ w) / np.maximum(deg, 1)
    return w


def _still_canthi(head: Head, side: str) -> np.ndarray:
    """0 at an eye's corners, 1 from 6 mm off them: a closing lid leaves its canthi in place
    (MakeHuman's closure unit moves them a little, which folds their hair-thin triangles)."""
    out = np.ones(head.n_vertices)
    for fp in (("3.11", "3.7") if side == "left" else ("3.8", "3.12")):
        if fp in head.points:
            out *= smoothstep(np.linalg.norm(head.vertices - head.point(fp), axis=1), 0.001, 0.006)
    return out


def _directions(head: Head, per_fap: dict[int, np.ndarray]) -> dict[int, np.ndarray]:
    """(n, 3) motion per unit of each skin FAP: its axis, or sliding over the eyeball near it."""
    out: dict[int, np.ndarray] = {}
    for fap in per_fap:
        zone = ZONES[fap]
        axis = np.asarray(FAPS[fap].axis, float)
        side = "left" if fap % 2 == 1 else "right"
        if zone.direction == "lid":
            out[fap] = lid_directions(head, side, axis[1])
        elif zone.kind == "cheek":
            # up (sliding over the ball near it), and forward where the lift bunches the skin
            w = np.maximum(per_fap[fap], 0.2)
            n0 = vertex_normals(head.vertices, head.faces)
            out[fap] = eye_slide_directions(head, side, axis[1]) + (cheek_bulge(head, zone) / w)[:, None] * n0
        else:
            out[fap] = np.tile(axis, (head.n_vertices, 1))
    return out


def _jaw(head: Head, per_fap: dict[int, np.ndarray], directions: dict[int, np.ndarray],
         unsupported: dict[int, str]) -> np.ndarray | None:
    """The jaw's weight per vertex (its translations become skin columns), or None when the
    head has no jaw joint."""
    if "jaw" not in head.pivots or "2.1" not in head.points:
        for fap in (JAW_ROTATION, *JAW_TRANSLATIONS):
            unsupported[fap] = "the head has no jaw joint or no feature point 2.1"
        return None
    jaw = jaw_map(head)
    for fap in JAW_TRANSLATIONS:
        per_fap[fap] = jaw
        directions[fap] = np.tile(np.asarray(FAPS[fap].axis, float), (head.n_vertices, 1))
    return jaw


def _weight_matrix(n: int, per_fap: dict[int, np.ndarray], negative: dict[int, np.ndarray],
                   excess: dict[int, np.ndarray], directions: dict[int, np.ndarray]
                   ) -> tuple[sp.csr_matrix, list[int], dict[int, int], dict[int, int]]:
    """The (3n, k) sparse matrix, one column per FAP (sorted), then one per negative zone, then
    one per zone of a FAP's part beyond its knee; its column FAPs; FAP -> column of its negative
    zone; FAP -> column of its excess zone."""
    cols: list[int] = []
    rows, colidx, data = [], [], []
    special: dict[str, dict[int, int]] = {"negative": {}, "excess": {}}
    items = ([(f, per_fap[f], None) for f in sorted(per_fap)] + [(f, negative[f], "negative") for f in sorted(negative)]
             + [(f, excess[f], "excess") for f in sorted(excess)])
    for fap, w, kind in items:
        if kind is not None:
            special[kind][fap] = len(cols)
        nz = np.nonzero(w > 1e-6)[0]
        j = len(cols)
        cols.append(fap)
        for k in range(3):
            vals = w[nz] * directions[fap][nz, k]
            keep = vals != 0
            rows.append(3 * nz[keep] + k)
            colidx.append(np.full(int(keep.sum()), j))
            data.append(vals[keep])
    weights = sp.csr_matrix((np.concatenate(data), (np.concatenate(rows), np.concatenate(colidx))),
                            shape=(3 * n, len(cols)))
    return weights, cols, special["negative"], special["excess"]


def _rigid_parts_missing(head: Head, unsupported: dict[int, str]) -> None:
    """Eye and head rotations of a head without eyeballs or without 7.1 go to ``unsupported``."""
    for fap, side in [*((f, s) for f, (s, _) in EYE_ROTATIONS.items()), *EYE_THRUST.items()]:
        if side not in head.eyes:
            unsupported[fap] = f"the head has no {side} eyeball"
    if "7.1" not in head.pivots:
        for fap in HEAD_ROTATIONS:
            unsupported[fap] = "the head has no feature point 7.1"
    if head.tongue is None or "lower" not in head.teeth:
        for fap in TONGUE:
            unsupported[fap] = "tongue: the head has no tongue"


def _head_weight(head: Head) -> np.ndarray:
    """How much of a head rotation each vertex takes: all of it above the chin, none at the cut."""
    y_cut = float(head.vertices[:, 1].min())
    y_chin = float(head.point("2.1")[1]) if "2.1" in head.points else y_cut + 0.04
    return smoothstep(head.vertices[:, 1], y_cut + 0.003, y_chin - 0.01)


def _normal_operators(head: Head) -> tuple[sp.csr_matrix, tuple[sp.csr_matrix, sp.csr_matrix]]:
    """Sparse operators for the deformed skin's normals: (n, m) vertex <- face incidence, and the
    two (m, n) edge differences of each face."""
    f = head.faces
    n, m = head.n_vertices, len(f)
    normal_matrix = sp.csr_matrix((np.ones(3 * m), (f.T.ravel(), np.tile(np.arange(m), 3))), shape=(n, m))
    rows = np.r_[np.arange(m), np.arange(m)]

    def edge(k: int) -> sp.csr_matrix:
        return sp.csr_matrix((np.r_[np.ones(m), -np.ones(m)], (rows, np.r_[f[:, k], f[:, 0]])), shape=(m, n))

    return normal_matrix, (edge(1), edge(2))
