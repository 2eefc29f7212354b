#!/usr/bin/env python3
"""Build fapreview's head asset from the MakeHuman head in Debian's ``assimp-testmodels``.

Why a script: the committed asset (``meshes/makehuman/``) must be reproducible from its CC0 sources,
and every feature point it names must say how it was found, so that an expert can check it.

Sources (both CC0, see ``meshes/README.md``):

* ``/usr/share/assimp/models/Collada/human.zae`` (md5 below): the MakeHuman hm08 body, read here
  straight from the Collada XML so that the original vertex order survives (a loader through
  assimp or trimesh splits UV seams and reorders the vertices).
* MakeHuman 1.3.2's CC0 expression units (``makehuman/data/targets.npz`` in the PyPI wheel,
  fetched with ``pip download --no-deps``; sha256 below). Three of them give anatomically shaped
  maps: ``mouth-open`` (the jaw), ``eye-{left,right}-closure`` (the upper lids) and the eyebrow
  units (the brow tint). Only derived per-vertex maps are committed.

Run ``python meshes/build_head.py`` (or ``make head``); it writes ``meshes/makehuman/``.
"""

from __future__ import annotations

import argparse
import collections
import hashlib
import io
import json
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from fapreview.core.faps import fapu0_from_points  # noqa: E402
from fapreview.face.mesh import vertex_normals  # noqa: E402
from fapreview.face.teeth import make_teeth  # noqa: E402

ZAE = Path("/usr/share/assimp/models/Collada/human.zae")
ZAE_MD5 = "875165d86d45420d2bf5cbf995678171"
N_BODY = 13380
WHEEL = "makehuman==1.3.2"
WHEEL_SHA256 = "384f0553a66659be95ff05b7c2d2d837376062f1d525dbd8920b029c4c6fa85e"
NS = {"c": "http://www.collada.org/2005/11/COLLADASchema"}

#: The neck is cut along the edge loop through the front midline vertex nearest this height (m).
NECK_CUT_Y = 1.40
#: Skin colour: the export's own ``DefaultSkin`` diffuse colour (human.dae, library_effects).
SKIN_RGB = (0.5903, 0.4400, 0.3380)
LIP_RGB = (0.62, 0.33, 0.30)
BROW_RGB = (0.22, 0.15, 0.10)
CAVITY_RGB = (0.08, 0.02, 0.02)


class BuildError(SystemExit):
    def __init__(self, message: str) -> None:
        super().__init__(f"build_head: {message}")


# --------------------------------------------------------------------------------------- sources
def read_zae(path: Path) -> dict[str, dict[str, np.ndarray]]:
    if not path.is_file():
        raise BuildError(f"{path} is missing: install Debian's assimp-testmodels (apt-get install assimp-testmodels)")
    data = path.read_bytes()
    md5 = hashlib.md5(data).hexdigest()
    if md5 != ZAE_MD5:
        raise BuildError(f"{path} has md5 {md5}, expected {ZAE_MD5}: a different human.zae; "
                         "the feature points below were chosen on that exact file")
    with zipfile.ZipFile(io.BytesIO(data)) as zf:
        root = ET.fromstring(zf.read("human.dae"))
        texture = zf.read("textures/brown_eye.png")
    out: dict[str, dict[str, np.ndarray]] = {}
    for geom in root.iterfind(".//c:geometry", NS):
        mesh = geom.find("c:mesh", NS)
        sources = {s.get("id"): np.array(s.find("c:float_array", NS).text.split(), float)
                   for s in mesh.iterfind("c:source", NS)}
        poly = mesh.find("c:polylist", NS)
        vcount = np.array(poly.find("c:vcount", NS).text.split(), int)
        if not np.all(vcount == 4):
            raise BuildError(f"{geom.get('name')}: expected quads only")
        inputs = {i.get("semantic"): int(i.get("offset")) for i in poly.iterfind("c:input", NS)}
        idx = np.array(poly.find("c:p", NS).text.split(), int).reshape(-1, len(inputs))
        name = geom.get("name")
        pos = next(v for k, v in sources.items() if k.endswith("-Position")).reshape(-1, 3)
        uv = next(v for k, v in sources.items() if k.endswith("-UV")).reshape(-1, 2)
        out[name] = {"pos": pos, "uv": uv, "quad_v": idx[:, inputs["VERTEX"]].reshape(-1, 4),
                     "quad_uv": idx[:, inputs["TEXCOORD"]].reshape(-1, 4)}
    out["_texture"] = {"png": np.frombuffer(texture, np.uint8)}
    body = out.get("human-base")
    if body is None or len(body["pos"]) != N_BODY:
        n = None if body is None else len(body["pos"])
        raise BuildError(f"human-base has {n} vertices, expected {N_BODY}")
    return out


def load_units(cache: Path) -> tuple[dict[str, tuple[np.ndarray, np.ndarray]], str]:
    """MakeHuman's caucasian expression units as (vertex ids, displacement in metres)."""
    cache.mkdir(parents=True, exist_ok=True)
    wheels = sorted(cache.glob("makehuman-1.3.2-*.whl"))
    if not wheels:
        subprocess.run([sys.executable, "-m", "pip", "download", "--no-deps", WHEEL, "-d", str(cache)],
                       check=True)
        wheels = sorted(cache.glob("makehuman-1.3.2-*.whl"))
    wheel = wheels[0]
    sha = hashlib.sha256(wheel.read_bytes()).hexdigest()
    if sha != WHEEL_SHA256:
        raise BuildError(f"{wheel.name} has sha256 {sha}, expected {WHEEL_SHA256}")
    with zipfile.ZipFile(wheel) as zf:
        z = np.load(io.BytesIO(zf.read("makehuman/data/targets.npz")))
        units = {}
        prefix = "targets/expression/units/caucasian/"
        for key in z.files:
            if key.startswith(prefix) and key.endswith(".index"):
                name = key[len(prefix):-len(".index")]
                idx = z[key].astype(int)
                vec = z[key[:-len(".index")] + ".vector"].astype(float).reshape(-1, 3) * 1e-4
                keep = idx < N_BODY  # higher ids are helper geometry (teeth, tongue) not exported
                units[name] = (idx[keep], vec[keep])
    return units, wheel.name


def unit_magnitude(units: dict, name: str) -> np.ndarray:
    out = np.zeros(N_BODY)
    idx, vec = units[name]
    out[idx] = np.linalg.norm(vec, axis=1)
    return out


# -------------------------------------------------------------------------------------- topology
class Topology:
    """Quad adjacency of the body, for walking MakeHuman's edge loops (rings round mouth and eyes)."""

    def __init__(self, quads: np.ndarray, pos: np.ndarray) -> None:
        self.pos = pos
        self.quads = quads
        self.nb: dict[int, set[int]] = collections.defaultdict(set)
        self.edge_faces: dict[frozenset, list[int]] = collections.defaultdict(list)
        for fi, f in enumerate(quads):
            for a in range(4):
                u, w = int(f[a]), int(f[(a + 1) % 4])
                self.nb[u].add(w)
                self.nb[w].add(u)
                self.edge_faces[frozenset((u, w))].append(fi)

    def ring(self, start: int) -> list[int]:
        """The edge loop through ``start`` that leaves it towards +x (a closed ring, or a path)."""
        b = max(self.nb[start], key=lambda k: self.pos[k, 0])
        out = [start, b]
        while len(out) < 400:
            excl = set()
            for fi in self.edge_faces[frozenset((out[-2], out[-1]))]:
                excl |= {int(x) for x in self.quads[fi]}
            nxt = [k for k in self.nb[out[-1]] if k not in excl]
            if len(nxt) != 1 or nxt[0] == out[0] or nxt[0] in out:
                break
            out.append(nxt[0])
        return out

    def flood(self, seeds: list[int], walls: set[int], allowed: np.ndarray) -> set[int]:
        seen = set(seeds)
        todo = list(seeds)
        while todo:
            v = todo.pop()
            for k in self.nb[v]:
                if k not in seen and k not in walls and allowed[k]:
                    seen.add(k)
                    todo.append(k)
        return seen


def mirror_vertex(pos: np.ndarray, v: int) -> int:
    target = pos[v] * np.array([-1.0, 1.0, 1.0])
    j = int(np.argmin(np.linalg.norm(pos - target, axis=1)))
    if np.linalg.norm(pos[j] - target) > 1e-5:
        raise BuildError(f"vertex {v} has no mirror image: the mesh is not symmetric there")
    return j


# ------------------------------------------------------------------------------- feature points
def choose_points(body: dict, eyes: dict, units: dict) -> tuple[dict, dict]:
    """Every feature point as a body vertex (or, for the pupils, a point on the eyeball), with how."""
    pos = body["pos"]
    topo = Topology(body["quad_v"], pos)
    pts: dict[str, dict] = {}

    def put(fp: str, v: int, how: str, uncertain: bool = False) -> None:
        pts[fp] = {"source_vertex": int(v), "how": how, "uncertain": uncertain}

    def mirror(fp_left: str, fp_right: str) -> None:
        left = pts[fp_left]
        put(fp_right, mirror_vertex(pos, left["source_vertex"]),
            f"mirror image (x -> -x) of {fp_left}, the mesh being symmetric", left["uncertain"])

    midline = np.where(np.abs(pos[:, 0]) < 1e-5)[0]
    mouth_open = unit_magnitude(units, "mouth-open")

    # --- lips: MakeHuman's concentric edge loops round the mouth
    # Midline profile: the upper lip's chain turns into the mouth; its lowest vertex touching the
    # lower lip is the inner contour; its most anterior vertex is labrale superius.
    face_mid = midline[(pos[midline, 1] > 1.47) & (pos[midline, 1] < 1.505) & (pos[midline, 2] > 0.135)]
    upper = face_mid[mouth_open[face_mid] < 0.3 * mouth_open.max()]
    lower = face_mid[mouth_open[face_mid] >= 0.7 * mouth_open.max()]
    v22 = int(upper[np.argmin(pos[upper, 1])])
    v23 = int(lower[np.argmax(pos[lower, 1])])
    v81 = int(upper[np.argmax(pos[upper, 2])])
    inner = topo.ring(v22)
    outer = topo.ring(v81)
    if v23 not in inner:
        raise BuildError("the inner lip loop through 2.2 does not pass through 2.3")
    put("2.2", v22, "midline vertex of the upper lip (not moved by MakeHuman's mouth-open unit) "
        "with the lowest y: where it meets the lower lip")
    put("2.3", v23, "midline vertex of the lower lip (moved by mouth-open) with the highest y; it "
        "lies on the same edge loop as 2.2 (the innermost loop round the mouth)")
    put("8.1", v81, "most anterior midline vertex of the upper lip (labrale superius), taken as "
        "the middle of the outer contour", uncertain=True)
    corner_in = max(inner, key=lambda k: pos[k, 0])
    corner_out = max(outer, key=lambda k: pos[k, 0])
    put("2.4", corner_in, "most lateral (+x) vertex of the innermost edge loop round the mouth "
        "(the loop through 2.2 and 2.3)")
    put("8.3", corner_out, "most lateral (+x) vertex of the edge loop through 8.1 (outer contour)")
    i8_2 = outer.index(corner_out)
    lower_outer = [k for k in outer[i8_2:] if abs(pos[k, 0]) < 1e-5]
    if not lower_outer:
        raise BuildError("the outer lip loop does not come back to the midline")
    put("8.2", lower_outer[0], "midline vertex of the lower lip on the edge loop through 8.1 (the "
        "loop closes round the mouth there: the lower lip's vermilion border)", uncertain=True)

    def halfway(loop: list[int], a: int, b: int, upper_side: bool) -> int:
        ia, ib = loop.index(a), loop.index(b)
        arc = loop[min(ia, ib):max(ia, ib) + 1] if upper_side else loop[max(ia, ib):] + loop[:1]
        target = (pos[a, 0] + pos[b, 0]) / 2
        return int(min(arc, key=lambda k: abs(pos[k, 0] - target)))

    put("2.6", halfway(inner, v22, corner_in, True), "vertex of the inner loop's upper arc whose x "
        "is nearest halfway between 2.2 and 2.4")
    put("2.8", halfway(inner, v22, corner_in, False), "vertex of the inner loop's lower arc whose x "
        "is nearest halfway between 2.3 and 2.4")
    put("8.5", halfway(outer, v81, corner_out, True), "vertex of the outer loop's upper arc whose x "
        "is nearest halfway between 8.1 and 8.3", uncertain=True)
    put("8.7", halfway(outer, v81, corner_out, False), "vertex of the outer loop's lower arc whose x "
        "is nearest halfway between 8.2 and 8.3", uncertain=True)

    # --- nose
    nose_mid = midline[(pos[midline, 1] > 1.50) & (pos[midline, 1] < 1.53) & (pos[midline, 2] > 0.14)]
    tip = int(nose_mid[np.argmax(pos[nose_mid, 2])])
    put("9.3", tip, "most anterior midline vertex of the nose (pronasale)")
    # subnasale: the sharpest bend of the outer midline profile (walked along midline edges from
    # the nose tip down to 8.1) between the two
    prof = [tip]
    while prof[-1] != v81 and len(prof) < 60:
        nxt = [k for k in topo.nb[prof[-1]] if abs(pos[k, 0]) < 1e-5 and k not in prof
               and pos[k, 1] < pos[prof[-1], 1]]
        if not nxt:
            raise BuildError("the midline profile from the nose tip does not reach 8.1")
        prof.append(max(nxt, key=lambda k: pos[k, 2]))
    bends = []
    for a, b, c in zip(prof, prof[1:], prof[2:]):
        u = pos[b, 1:] - pos[a, 1:]
        w = pos[c, 1:] - pos[b, 1:]
        cos = float(u @ w / (np.linalg.norm(u) * np.linalg.norm(w)))
        bends.append((cos, int(b)))
    put("9.15", min(bends)[1], "the sharpest bend of the outer midline profile (walked along midline "
        "edges from the nose tip to 8.1): subnasale, where the columella meets the upper lip")
    dil = unit_magnitude(units, "nose-left-dilatation")
    put("9.1", int(np.argmax(dil)), "vertex moved most by MakeHuman's nose-left-dilatation unit "
        "(the left nostril's outer border)", uncertain=True)

    # --- chin
    mo = mouth_open
    chin = midline[mo[midline] > 0.9 * mo.max()]
    put("2.1", int(np.argmax(mo)), "vertex moved most by MakeHuman's mouth-open unit, on the midline "
        "at the bottom of the chin's front curve (gnathion)")
    boss = chin[(pos[chin, 1] < pos[v23, 1] - 0.015) & (pos[chin, 1] > pos[int(np.argmax(mo)), 1])]
    # below the labiomental sulcus (the deepest midline point under the lower lip): the highest
    # point of the window is the lower lip's own bulge, not the chin
    boss = boss[np.argsort(-pos[boss, 1])]  # downwards
    k = 0
    while k + 1 < len(boss) and pos[boss[k + 1], 2] <= pos[boss[k], 2]:
        k += 1  # down the lower lip's bulge into the sulcus
    boss = boss[k + 1:] if k + 1 < len(boss) else boss
    put("2.10", int(boss[np.argmax(pos[boss, 2])]), "most anterior midline vertex of the chin below "
        "the labiomental sulcus (where the midline profile, walked down from 15 mm under 2.3, first turns "
        "forward again) "
        "and above 2.1: pogonion, the chin boss")

    # --- eyes: the lid margin is the edge loop through the upper lid vertex moved most by closure
    closure = unit_magnitude(units, "eye-left-closure")
    v31 = int(np.argmax(closure))
    lid = topo.ring(v31)
    lower_lid = [k for k in lid if pos[k, 1] < pos[v31, 1] - 0.004]
    v33 = int(min(lower_lid, key=lambda k: abs(pos[k, 0] - pos[v31, 0])))
    put("3.1", v31, "vertex moved most by MakeHuman's eye-left-closure unit: the middle of the upper "
        "lid's margin")
    put("3.3", v33, "vertex of the lid-margin edge loop (the loop through 3.1) on the lower lid "
        "straight below 3.1 (nearest x)")
    put("3.7", int(max(lid, key=lambda k: pos[k, 0])), "most lateral (+x) vertex of the lid-margin "
        "loop: outer corner of the left eye")
    put("3.11", int(min(lid, key=lambda k: pos[k, 0])), "most medial vertex of the lid-margin loop: "
        "inner corner of the left eye")

    # --- brows: MakeHuman's eyebrow units
    for fp, unit_name in (("4.1", "eyebrows-left-inner-up"), ("4.3", "eyebrows-left-up"),
                          ("4.5", "eyebrows-left-extern-up")):
        put(fp, int(np.argmax(unit_magnitude(units, unit_name))),
            f"vertex moved most by MakeHuman's {unit_name} unit", uncertain=(fp == "4.3"))

    # --- cheeks (no unit matches; geometric, uncertain)
    front = pos[:, 2] > 0.10
    def surface_near(x: float, y: float) -> int:
        cand = np.where(front & (np.abs(pos[:, 0] - x) < 0.004) & (np.abs(pos[:, 1] - y) < 0.004))[0]
        return int(cand[np.argmax(pos[cand, 2])])
    p37, p83, p33 = pos[pts["3.7"]["source_vertex"]], pos[corner_out], pos[v33]
    put("5.1", surface_near((p37[0] + p83[0]) / 2 + 0.008, (p33[1] + p83[1]) / 2 - 0.005),
        "front-most vertex near the middle of the cheek: x 8 mm lateral of halfway between 3.7 and "
        "8.3, y 5 mm below halfway between 3.3 and 8.3", uncertain=True)
    # 20 mm (not 12) below the lid: lift_l_cheek moves 5.3 by up to ~18 mm (Greta's AU6, 400 ENS
    # units); a point closer to the lid than that would have to pass the lower lid's margin, which
    # no skin can do without folding. The malar prominence lies this far below the lid margin.
    put("5.3", surface_near(p37[0] - 0.004, p33[1] - 0.020),
        "front-most vertex 20 mm below the lower lid and 4 mm medial of the outer eye corner "
        "(the cheek bone's prominence, below the infraorbital rim)", uncertain=True)

    for left, right in (("2.4", "2.5"), ("2.6", "2.7"), ("2.8", "2.9"), ("8.3", "8.4"), ("8.5", "8.6"),
                        ("8.7", "8.8"), ("3.1", "3.2"), ("3.3", "3.4"), ("3.7", "3.12"), ("3.11", "3.8"),
                        ("4.1", "4.2"), ("4.3", "4.4"), ("4.5", "4.6"), ("5.1", "5.2"), ("5.3", "5.4"),
                        ("9.1", "9.2")):
        mirror(left, right)

    # --- pupils: points on the eyeball (the iris centre of the texture), not skin vertices
    for fp, eye in (("3.5", "left"), ("3.6", "right")):
        e = eyes[eye]
        j = int(np.argmin(np.linalg.norm(e["uv"] - e["iris_uv"], axis=1)))
        pts[fp] = {"point": [float(c) for c in e["vertices"][j]], "mesh": f"eye_{eye}",
                   "how": f"the eyeball vertex whose texture coordinate is nearest the iris centre of "
                          f"brown_eye.png ({e['iris_uv'][0]:.3f}, {e['iris_uv'][1]:.3f})",
                   "uncertain": False}

    # --- 7.1 top of the spine: no surface point; uncertain estimate
    y71 = float(pos[corner_out, 1])
    sl = midline[np.abs(pos[midline, 1] - (pos[int(np.argmax(mo)), 1] - 0.01)) < 0.01]
    zf, zb = float(pos[sl, 2].max()), float(pos[sl, 2].min())
    z71 = zb + 0.35 * (zf - zb)
    pts["7.1"] = {"point": [0.0, y71, z71], "mesh": None,
                  "how": "estimate, not a surface point: on the midline at the height of the lip "
                         "corners (about the atlas), 35% of the way from the back to the front of the "
                         "neck's midline slice 1 cm below 2.1", "uncertain": True}
    extras = {"jaw_rotation_fit": fit_jaw(pos, units), "lip_inner_loop": inner, "lid_loop_left": lid,
              "lid_loop_right": topo.ring(mirror_vertex(pos, v31))}
    return pts, extras


def fit_jaw(pos: np.ndarray, units: dict) -> dict:
    """The jaw joint as the rotation axis (parallel to x) that best explains mouth-open's motion."""
    idx, vec = units["mouth-open"]
    mag = np.linalg.norm(vec, axis=1)
    k = mag > 0.9 * mag.max()
    p, d = pos[idx[k]], vec[k]
    n = int(k.sum())
    a = np.r_[np.c_[-p[:, 2], np.ones(n), np.zeros(n)], np.c_[p[:, 1], np.zeros(n), -np.ones(n)]]
    b = np.r_[d[:, 1], d[:, 2]]
    theta, bz, cy = np.linalg.lstsq(a, b, rcond=None)[0]
    return {"joint": [0.0, float(cy / theta), float(bz / theta)], "angle_rad": float(theta),
            "how": "least-squares rotation axis (parallel to x) of the vertices that MakeHuman's "
                   "mouth-open unit moves by at least 90% of its largest displacement"}


# ------------------------------------------------------------------------------------- geometry
def triangulate(quads: np.ndarray) -> np.ndarray:
    return np.r_[quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]


def eyes_from(geom: dict) -> dict:
    """Split the eye geometry into its four shells; keep the textured inner ball of each eye (the
    outer shell is the cornea, mapped to a plain white disc of the texture)."""
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    pos, quads, quv, uv = geom["pos"], geom["quad_v"], geom["quad_uv"], geom["uv"]
    r = quads.ravel()
    c = np.roll(quads, -1, axis=1).ravel()
    graph = sp.coo_matrix((np.ones(len(r)), (r, c)), shape=(len(pos), len(pos)))
    n, label = connected_components(graph, directed=False)
    out = {}
    for comp in range(n):
        faces = quads[label[quads[:, 0]] == comp]
        fuv = quv[label[quads[:, 0]] == comp]
        if uv[fuv].min(axis=(0, 1))[0] > 0.8:  # the cornea shell
            continue
        side = "left" if pos[faces[0, 0], 0] > 0 else "right"
        # un-weld by (position, uv) so that each corner keeps its texture coordinate
        pairs = np.stack([faces.ravel(), fuv.ravel()], axis=1)
        uniq, inv = np.unique(pairs, axis=0, return_inverse=True)
        verts = pos[uniq[:, 0]]
        centre = fit_sphere(pos[np.unique(faces)])
        # the texture holds two eyes: the one in the lower-left quadrant (v < 0.5) is the
        # left eye's, if this shell's texture coordinates lie there
        tuv = uv[uniq[:, 1]]
        iris_uv = np.array([0.288, 0.292]) if tuv[:, 1].mean() < 0.5 else np.array([0.706, 0.707])
        out[side] = {"vertices": verts, "uv": tuv, "faces": triangulate(inv.reshape(-1, 4)),
                     "centre": centre, "iris_uv": iris_uv}
    if set(out) != {"left", "right"}:
        raise BuildError("could not find two textured eyeballs in human-highpolyeyes")
    return out


def fit_sphere(p: np.ndarray) -> np.ndarray:
    a = np.c_[2 * p, np.ones(len(p))]
    s = np.linalg.lstsq(a, (p ** 2).sum(1), rcond=None)[0]
    return s[:3]


def smoothstep(x: np.ndarray, a: float, b: float) -> np.ndarray:
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def build(out_dir: Path, cache: Path) -> None:
    geoms = read_zae(ZAE)
    units, wheel_name = load_units(cache)
    body = geoms["human-base"]
    pos = body["pos"]
    eyes = eyes_from(geoms["human-highpolyeyes"])
    points, extras = choose_points(body, eyes, units)

    # the cut: the edge loop round the neck through the front midline vertex nearest NECK_CUT_Y,
    # so that the neck ends in a clean ring; keep everything above it (a flood from the crown)
    topo = Topology(body["quad_v"], pos)
    mid = np.where((np.abs(pos[:, 0]) < 1e-5) & (pos[:, 2] > 0.05) & (pos[:, 1] < 1.44))[0]
    start = int(mid[np.argmin(np.abs(pos[mid, 1] - NECK_CUT_Y))])
    neck = topo.ring(start)
    if neck[0] not in topo.nb[neck[-1]]:
        raise BuildError("the neck loop does not close")
    crown = int(np.argmax(pos[:, 1]))
    above = topo.flood([crown], set(neck), np.ones(N_BODY, bool)) | set(neck)
    if any(pos[v, 1] < 1.30 for v in above):
        raise BuildError("the neck loop does not separate the head from the body")
    keep = np.array(sorted(above))  # ascending: original order kept
    local = -np.ones(N_BODY, int)
    local[keep] = np.arange(len(keep))
    quads = body["quad_v"]
    quads = quads[np.all(local[quads] >= 0, axis=1)]
    faces = local[triangulate(quads)]
    verts = pos[keep]

    for fp, rec in points.items():
        if "source_vertex" in rec:
            if local[rec["source_vertex"]] < 0:
                raise BuildError(f"feature point {fp} (v{rec['source_vertex']}) is below the neck cut")
            rec["vertex"] = int(local[rec["source_vertex"]])
            rec["position"] = [float(c) for c in pos[rec["source_vertex"]]]

    # --- per-vertex maps the deformation uses (derived from the CC0 units)
    mo = unit_magnitude(units, "mouth-open")[keep]
    mo = mo / mo.max()
    jaw = np.clip((mo - 0.1) / 0.8, 0.0, 1.0)  # upper lip (<0.1 of the chin's motion) stays put
    lid_l = unit_magnitude(units, "eye-left-closure")[keep]
    lid_r = unit_magnitude(units, "eye-right-closure")[keep]
    lid_l = np.clip(lid_l / lid_l[points["3.1"]["vertex"]], 0, 1)
    lid_r = np.clip(lid_r / lid_r[points["3.2"]["vertex"]], 0, 1)

    # the corner puller (smile) unit: where the skin round a lip corner follows it (nasolabial
    # region, cheek); one map for both sides, split by the deformation's side ramp
    cp = unit_magnitude(units, "mouth-corner-puller")[keep]
    cp = np.clip(cp / cp[points["8.3"]["vertex"]], 0.0, 1.0)
    # contact arcs: the innermost lip loop (+1 upper arc, -1 lower arc, 0 at the two corners) and
    # each eye's lid-margin loop (+1 upper lid, -1 lower lid, 0 at the corners), for the
    # deformation's ordering guards (the upper lip never below the lower one, nor lid below lid)
    def arcs(loop: list[int], y_split: float, corners: tuple[int, int]) -> np.ndarray:
        out = np.zeros(len(keep))
        for k in loop:
            if k in corners or local[k] < 0:
                continue
            out[local[k]] = 1.0 if pos[k, 1] >= y_split else -1.0
        return out

    lip_loop = extras["lip_inner_loop"]
    c_l, c_r = max(lip_loop, key=lambda k: pos[k, 0]), min(lip_loop, key=lambda k: pos[k, 0])
    # the loop starts at 2.2 and leaves towards +x along the upper arc, reaches the left corner,
    # comes back along the lower arc through 2.3 to the right corner and up to 2.2
    i_l, i_r = lip_loop.index(c_l), lip_loop.index(c_r)
    contact = np.zeros(len(keep))
    for i, k in enumerate(lip_loop):
        if k in (c_l, c_r):
            continue
        contact[local[k]] = 1.0 if (i < i_l or i > i_r) else -1.0
    lid_maps = {}
    for side, loop in (("left", extras["lid_loop_left"]), ("right", extras["lid_loop_right"])):
        ends = (max(loop, key=lambda k: pos[k, 0]), min(loop, key=lambda k: pos[k, 0]))
        a, b = pos[ends[0]], pos[ends[1]]
        chord = lambda k: a[1] + (pos[k, 0] - a[0]) / (b[0] - a[0]) * (b[1] - a[1])  # noqa: E731
        m = np.zeros(len(keep))
        for k in loop:
            if k not in ends:
                m[local[k]] = 1.0 if pos[k, 1] > chord(k) else -1.0
        lid_maps[side] = m

    # --- mouth interior: flood from inside the lips, walled by the innermost lip loop
    inner = set(topo.ring(points["2.2"]["source_vertex"]))
    allowed = np.zeros(N_BODY, bool)
    allowed[keep] = True
    v22 = points["2.2"]["source_vertex"]
    behind = [k for k in topo.nb[v22] if k not in inner and pos[k, 2] < pos[v22, 2]]
    cavity = topo.flood(behind, inner, allowed)
    if len(cavity) > 2000:
        raise BuildError(f"the mouth interior flood reached {len(cavity)} vertices: the lips are not closed")
    cav = np.zeros(len(keep), bool)
    cav[local[list(cavity)]] = True

    # --- colours: skin, lips (inside the outer lip loop), brows (eyebrow units), dark cavity
    colors = np.tile(np.array(SKIN_RGB), (len(keep), 1))
    outer_ring = topo.ring(points["8.1"]["source_vertex"])
    lips = topo.flood([points["2.2"]["source_vertex"], points["2.3"]["source_vertex"]],
                      set(outer_ring), allowed) - cavity
    lipmask = np.zeros(len(keep))
    lipmask[local[list(lips | set(outer_ring))]] = 1.0
    lipmask[local[list(outer_ring)]] = 0.5
    colors = colors * (1 - lipmask[:, None]) + np.array(LIP_RGB) * lipmask[:, None]
    # brows: a band along the polyline 4.1-4.3-4.5 (4.2-4.4-4.6), 3 mm below to 4 mm above it in
    # y, narrowing towards the outer end; only on the front of the face
    brow = np.zeros(len(keep))
    for chain in (("4.1", "4.3", "4.5"), ("4.2", "4.4", "4.6")):
        q = np.array([points[fp]["position"] for fp in chain])
        side = np.sign(q[0, 0])
        near = (np.sign(verts[:, 0]) == side) & (verts[:, 2] > q[:, 2].min() - 0.012)
        for a, b, t0, t1 in ((q[0], q[1], 1.0, 0.9), (q[1], q[2], 0.9, 0.55)):
            seg = b[:2] - a[:2]
            t = np.clip(((verts[:, :2] - a[:2]) @ seg) / (seg @ seg), 0, 1)
            closest = a[:2] + t[:, None] * seg
            dy = verts[:, 1] - closest[:, 1]
            dx = np.abs(verts[:, 0] - closest[:, 0])
            half = 0.0055 * (t0 + (t1 - t0) * t)
            band = (1 - smoothstep(np.abs(dy - 0.0008), half * 0.6, half)) * (1 - smoothstep(dx, 0.001, 0.003))
            brow = np.maximum(brow, band * near)
    brow = brow * 0.85
    colors = colors * (1 - brow[:, None]) + np.array(BROW_RGB) * brow[:, None]
    depth = smoothstep(-(verts[:, 2] - pos[v22, 2]), 0.0, 0.006)  # darker deeper in
    dark = cav * (0.6 + 0.4 * depth)
    colors = colors * (1 - dark[:, None]) + np.array(CAVITY_RGB) * dark[:, None]
    rgba = np.c_[np.round(colors * 255), np.full(len(keep), 255)].astype(np.uint8)

    # --- FAPU0 through the core's definition
    fp_pos = {fp: np.asarray(r.get("position", r.get("point")), float) for fp, r in points.items()}
    fapu0 = fapu0_from_points(fp_pos)

    # --- teeth: generated by fapreview (fapreview/face/teeth.py), not MakeHuman's; fitted inside
    # the mouth cavity from 2.2, 2.3 and MW0, each tooth kept 1.2 mm off the skin
    try:
        teeth = make_teeth(verts, faces, {fp: fp_pos[fp] for fp in ("2.2", "2.3")}, fapu0.MW0)
    except ValueError as err:
        raise BuildError(f"teeth: {err}") from None

    out_dir.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(
        out_dir / "head.npz",
        vertices=verts.astype(np.float32), faces=faces.astype(np.int32),
        normals=vertex_normals(verts, faces).astype(np.float32), colors=rgba,
        source_index=keep.astype(np.int32),
        map_jaw=jaw.astype(np.float32), map_lid_upper_left=lid_l.astype(np.float32),
        map_lid_upper_right=lid_r.astype(np.float32), map_mouth_interior=cav,
        map_corner_puller=cp.astype(np.float32), map_lip_contact=contact.astype(np.float32),
        map_lid_margin_left=lid_maps["left"].astype(np.float32),
        map_lid_margin_right=lid_maps["right"].astype(np.float32),
        **{f"eye_{s}_{k}": (eyes[s][k].astype(np.int32) if k == "faces" else eyes[s][k].astype(np.float32))
           for s in ("left", "right") for k in ("vertices", "uv", "faces", "centre")},
        **{f"teeth_{k}": (a if a.dtype.kind in "iu" else a.astype(np.float32)) for k, a in teeth.items()},
    )
    from PIL import Image

    tex = Image.open(io.BytesIO(geoms["_texture"]["png"].tobytes())).convert("RGB").resize((512, 512))
    tex.save(out_dir / "eye_texture.png", optimize=True)
    doc = {
        "format": "fapreview head 1",
        "axes": "metres; MPEG-4 neutral-face axes: +x the face's own left, +y up, +z forward (gaze)",
        "source": {"file": str(ZAE), "md5": ZAE_MD5, "vertices_in_source": N_BODY,
                   "kept": f"the {len(keep)} vertices (head and neck) above the edge loop round the neck "
                           f"through the front midline vertex nearest y = {NECK_CUT_Y} m, in their "
                           "original order; 'source_vertex' is the hm08 index",
                   "units": f"MakeHuman 1.3.2 expression units from {wheel_name} (sha256 {WHEEL_SHA256})",
                   "licence": "MakeHuman (CC0), from assimp's test models"},
        "fapu0": fapu0.as_dict(),
        "pivots": {"jaw": extras["jaw_rotation_fit"],
                   "eye_left": [float(c) for c in eyes["left"]["centre"]],
                   "eye_right": [float(c) for c in eyes["right"]["centre"]],
                   "eye_centre_how": "least-squares sphere through each textured eyeball's vertices"},
        "maps": {"jaw": "clip((m - 0.1) / 0.8, 0, 1), m = |mouth-open| / its largest value",
                 "lid_upper_left/right": "|eye-*-closure| / its value at 3.1 (3.2), clipped to 1",
                 "mouth_interior": "vertices reached from behind 2.2 without crossing the innermost "
                                   "lip loop (drawn dark)",
                 "corner_puller": "|mouth-corner-puller| / its value at 8.3, clipped to 1 (both sides)",
                 "lip_contact": "innermost lip loop: +1 upper arc, -1 lower arc, 0 corners and elsewhere",
                 "lid_margin_left/right": "lid-margin loop: +1 upper lid, -1 lower lid (split by the "
                                          "chord between the eye's corners), 0 corners and elsewhere"},
        "teeth": "teeth_upper_* (fixed to the skull) and teeth_lower_* (move with the jaw): generated "
                 "by fapreview/face/teeth.py, not from MakeHuman: 7 rounded boxes a side per arch on a "
                 "U-shaped curve sized from MW0, behind the inner lip contour (2.2, 2.3), each tooth at "
                 "least 1.2 mm inside the mouth cavity",
        "unsupported": {"6.1-6.4": "no tongue in this mesh", "9.8-9.11": "the teeth are two generated rigid arches "
                        "without feature points",
                        "10.x": "ears not rigged", "pupils": "iris and pupil are a texture"},
        "feature_points": dict(sorted(points.items(), key=lambda kv: [int(x) for x in kv[0].split(".")])),
    }
    (out_dir / "feature_points.json").write_text(json.dumps(doc, indent=1) + "\n", "utf-8")
    print(f"wrote {out_dir} ({len(keep)} vertices, {len(faces)} triangles)")
    for k, v in fapu0.as_dict().items():
        print(f"  {k} = {v * 1000:.2f} mm")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE / "makehuman")
    ap.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()) / "fapreview-build-head")
    args = ap.parse_args(argv)
    build(args.out, args.cache)


if __name__ == "__main__":
    main()
