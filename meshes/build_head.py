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
import dataclasses
import hashlib
import io
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from fapreview.core.datafile import dumps  # after the path above
from fapreview.core.faps import Fapu0, fapu0_from_points
from fapreview.face.falloff import smoothstep
from fapreview.face.mesh import vertex_normals
from fapreview.face.teeth import make_teeth, LOWER_EDGE
from fapreview.face.tongue import make_tongue, tongue_points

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
#: The mouth's lining just behind the lips (cheeks' inside, gums' surroundings): a shadowed pink,
#: darkening to CAVITY_RGB 30 mm in. Chosen by eye: the renderer casts no shadows, and an
#: all-dark cavity read as a black gap beside the near-side teeth in a three-quarter view.
MUCOSA_RGB = (0.50, 0.22, 0.22)


class BuildError(SystemExit):
    def __init__(self, message: str) -> None:
        super().__init__(f"build_head: {message}")


# --------------------------------------------------------------------------------------- sources
def _child(element: ET.Element, path: str) -> ET.Element:
    found = element.find(path, NS)
    if found is None:
        raise BuildError(f"human.dae: {element.get('name') or element.tag} has no {path}")
    return found


def _text(element: ET.Element, path: str) -> str:
    return _child(element, path).text or ""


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
        mesh = _child(geom, "c:mesh")
        sources = {s.get("id"): np.array(_text(s, "c:float_array").split(), float)
                   for s in mesh.iterfind("c:source", NS)}
        poly = _child(mesh, "c:polylist")
        vcount = np.array(_text(poly, "c:vcount").split(), int)
        if not np.all(vcount == 4):
            raise BuildError(f"{geom.get('name')}: expected quads only")
        inputs = {i.get("semantic"): int(i.attrib["offset"]) for i in poly.iterfind("c:input", NS)}
        idx = np.array(_text(poly, "c:p").split(), int).reshape(-1, len(inputs))
        name = geom.attrib["name"]
        pos = next(v for k, v in sources.items() if k and k.endswith("-Position")).reshape(-1, 3)
        uv = next(v for k, v in sources.items() if k and k.endswith("-UV")).reshape(-1, 2)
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
    pick = PointPicker(body, eyes, units)
    lips = pick.lips()
    pick.nose(lips["8.1"])
    pick.chin(lips["2.3"])
    lid, v31, v33 = pick.left_eye()
    pick.brows()
    pick.cheeks(lips["8.3"], v33)
    pick.mirror_right_side()
    pick.pupils()
    pick.spine_top(lips["8.3"])
    extras = {"jaw_rotation_fit": fit_jaw(pick.pos, units), "lip_inner_loop": lips["inner"],
              "lip_outer_loop": lips["outer"],
              "lid_loop_left": lid, "lid_loop_right": pick.topo.ring(mirror_vertex(pick.pos, v31))}
    return pick.pts, extras


class PointPicker:
    """Chooses the feature points group by group on the body's vertices; every point records
    how it was found (``how``) and whether the choice is uncertain, so that an expert can check it."""

    def __init__(self, body: dict, eyes: dict, units: dict) -> None:
        self.pos = body["pos"]
        self.topo = Topology(body["quad_v"], self.pos)
        self.eyes = eyes
        self.units = units
        self.pts: dict[str, dict] = {}
        self.midline = np.where(np.abs(self.pos[:, 0]) < 1e-5)[0]
        self.mouth_open = unit_magnitude(units, "mouth-open")

    def put(self, fp: str, v: int, how: str, uncertain: bool = False) -> None:
        self.pts[fp] = {"source_vertex": int(v), "how": how, "uncertain": uncertain}

    def mirror(self, fp_left: str, fp_right: str) -> None:
        left = self.pts[fp_left]
        self.put(fp_right, mirror_vertex(self.pos, left["source_vertex"]),
                 f"mirror image (x -> -x) of {fp_left}, the mesh being symmetric", left["uncertain"])

    def lips(self) -> dict:
        """2.2-2.8 and 8.1-8.7 of the left side, from MakeHuman's concentric edge loops round the
        mouth; returns the key vertices and loops the other groups need."""
        pos, midline, mouth_open, put = self.pos, self.midline, self.mouth_open, self.put
        # Midline profile: the upper lip's chain turns into the mouth; its lowest vertex touching the
        # lower lip is the inner contour; its most anterior vertex is labrale superius.
        face_mid = midline[(pos[midline, 1] > 1.47) & (pos[midline, 1] < 1.505) & (pos[midline, 2] > 0.135)]
        upper = face_mid[mouth_open[face_mid] < 0.3 * mouth_open.max()]
        lower = face_mid[mouth_open[face_mid] >= 0.7 * mouth_open.max()]
        v22 = int(upper[np.argmin(pos[upper, 1])])
        v23 = int(lower[np.argmax(pos[lower, 1])])
        v81 = int(upper[np.argmax(pos[upper, 2])])
        inner = self.topo.ring(v22)
        outer = self.topo.ring(v81)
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
        self._lip_midpoints(inner, outer, v22, v81, corner_in, corner_out)
        return {"2.3": v23, "8.1": v81, "8.3": corner_out, "inner": inner, "outer": outer}

    def _halfway(self, loop: list[int], a: int, b: int, upper_side: bool) -> int:
        pos = self.pos
        ia, ib = loop.index(a), loop.index(b)
        arc = loop[min(ia, ib):max(ia, ib) + 1] if upper_side else loop[max(ia, ib):] + loop[:1]
        target = (pos[a, 0] + pos[b, 0]) / 2
        return int(min(arc, key=lambda k: abs(pos[k, 0] - target)))

    def _lip_midpoints(self, inner: list[int], outer: list[int], v22: int, v81: int, corner_in: int,
                       corner_out: int) -> None:
        put, halfway = self.put, self._halfway
        put("2.6", halfway(inner, v22, corner_in, True), "vertex of the inner loop's upper arc whose x "
            "is nearest halfway between 2.2 and 2.4")
        put("2.8", halfway(inner, v22, corner_in, False), "vertex of the inner loop's lower arc whose x "
            "is nearest halfway between 2.3 and 2.4")
        put("8.5", halfway(outer, v81, corner_out, True), "vertex of the outer loop's upper arc whose x "
            "is nearest halfway between 8.1 and 8.3", uncertain=True)
        put("8.7", halfway(outer, v81, corner_out, False), "vertex of the outer loop's lower arc whose x "
            "is nearest halfway between 8.2 and 8.3", uncertain=True)

    def nose(self, v81: int) -> None:
        pos, midline, topo, put = self.pos, self.midline, self.topo, self.put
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
        for a, b, c in zip(prof, prof[1:], prof[2:], strict=False):  # consecutive triples
            u = pos[b, 1:] - pos[a, 1:]
            w = pos[c, 1:] - pos[b, 1:]
            cos = float(u @ w / (np.linalg.norm(u) * np.linalg.norm(w)))
            bends.append((cos, int(b)))
        put("9.15", min(bends)[1], "the sharpest bend of the outer midline profile (walked along midline "
            "edges from the nose tip to 8.1): subnasale, where the columella meets the upper lip")
        dil = unit_magnitude(self.units, "nose-left-dilatation")
        put("9.1", int(np.argmax(dil)), "vertex moved most by MakeHuman's nose-left-dilatation unit "
            "(the left nostril's outer border)", uncertain=True)

    def chin(self, v23: int) -> None:
        pos, mo, put = self.pos, self.mouth_open, self.put
        chin = self.midline[mo[self.midline] > 0.9 * mo.max()]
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

    def left_eye(self) -> tuple[list[int], int, int]:
        """The left lid's points; the lid margin is the edge loop through the upper lid vertex
        moved most by closure. Returns that loop, 3.1 and 3.3."""
        pos, put = self.pos, self.put
        closure = unit_magnitude(self.units, "eye-left-closure")
        v31 = int(np.argmax(closure))
        lid = self.topo.ring(v31)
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
        return lid, v31, v33

    def brows(self) -> None:
        for fp, unit_name in (("4.1", "eyebrows-left-inner-up"), ("4.3", "eyebrows-left-up"),
                              ("4.5", "eyebrows-left-extern-up")):
            self.put(fp, int(np.argmax(unit_magnitude(self.units, unit_name))),
                     f"vertex moved most by MakeHuman's {unit_name} unit", uncertain=(fp == "4.3"))

    def cheeks(self, corner_out: int, v33: int) -> None:
        """No unit matches the cheek points: geometric, uncertain."""
        pos = self.pos
        front = pos[:, 2] > 0.10

        def surface_near(x: float, y: float) -> int:
            cand = np.where(front & (np.abs(pos[:, 0] - x) < 0.004) & (np.abs(pos[:, 1] - y) < 0.004))[0]
            return int(cand[np.argmax(pos[cand, 2])])

        p37, p83, p33 = pos[self.pts["3.7"]["source_vertex"]], pos[corner_out], pos[v33]
        self.put("5.1", surface_near((p37[0] + p83[0]) / 2 + 0.008, (p33[1] + p83[1]) / 2 - 0.005),
                 "front-most vertex near the middle of the cheek: x 8 mm lateral of halfway between 3.7 and "
                 "8.3, y 5 mm below halfway between 3.3 and 8.3", uncertain=True)
        # 20 mm (not 12) below the lid: lift_l_cheek moves 5.3 by up to ~18 mm (Greta's AU6, 400 ENS
        # units); a point closer to the lid than that would have to pass the lower lid's margin, which
        # no skin can do without folding. The malar prominence lies this far below the lid margin.
        self.put("5.3", surface_near(p37[0] - 0.004, p33[1] - 0.020),
                 "front-most vertex 20 mm below the lower lid and 4 mm medial of the outer eye corner "
                 "(the cheek bone's prominence, below the infraorbital rim)", uncertain=True)

    def mirror_right_side(self) -> None:
        for left, right in (("2.4", "2.5"), ("2.6", "2.7"), ("2.8", "2.9"), ("8.3", "8.4"), ("8.5", "8.6"),
                            ("8.7", "8.8"), ("3.1", "3.2"), ("3.3", "3.4"), ("3.7", "3.12"), ("3.11", "3.8"),
                            ("4.1", "4.2"), ("4.3", "4.4"), ("4.5", "4.6"), ("5.1", "5.2"), ("5.3", "5.4"),
                            ("9.1", "9.2")):
            self.mirror(left, right)

    def pupils(self) -> None:
        """Points on the eyeball (the iris centre of the texture), not skin vertices."""
        for fp, eye in (("3.5", "left"), ("3.6", "right")):
            e = self.eyes[eye]
            j = int(np.argmin(np.linalg.norm(e["uv"] - e["iris_uv"], axis=1)))
            self.pts[fp] = {"point": [float(c) for c in e["vertices"][j]], "mesh": f"eye_{eye}",
                            "how": f"the eyeball vertex whose texture coordinate is nearest the iris centre of "
                                   f"brown_eye.png ({e['iris_uv'][0]:.3f}, {e['iris_uv'][1]:.3f})",
                            "uncertain": False}

    def spine_top(self, corner_out: int) -> None:
        """7.1, the top of the spine: no surface point; an uncertain estimate."""
        pos, midline = self.pos, self.midline
        y71 = float(pos[corner_out, 1])
        sl = midline[np.abs(pos[midline, 1] - (pos[int(np.argmax(self.mouth_open)), 1] - 0.01)) < 0.01]
        zf, zb = float(pos[sl, 2].max()), float(pos[sl, 2].min())
        z71 = zb + 0.35 * (zf - zb)
        self.pts["7.1"] = {"point": [0.0, y71, z71], "mesh": None,
                           "how": "estimate, not a surface point: on the midline at the height of the lip "
                                  "corners (about the atlas), 35% of the way from the back to the front of the "
                                  "neck's midline slice 1 cm below 2.1", "uncertain": True}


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


# ---------------------------------------------------------------------------------------- build
@dataclasses.dataclass(frozen=True)
class Cut:
    """The head and neck cut out of the body: ``keep`` (ascending hm08 indices, the original
    order), ``local`` (hm08 index -> head index, -1 below the cut), triangles and vertices."""

    topo: Topology
    keep: np.ndarray
    local: np.ndarray
    faces: np.ndarray
    verts: np.ndarray


def build(out_dir: Path, cache: Path) -> None:
    geoms = read_zae(ZAE)
    units, wheel_name = load_units(cache)
    body = geoms["human-base"]
    pos = body["pos"]
    eyes = eyes_from(geoms["human-highpolyeyes"])
    points, extras = choose_points(body, eyes, units)
    cut = cut_head(body)
    attach_points(points, cut, pos)
    maps = deformation_maps(units, cut, points)
    maps.update(contact_maps(extras, cut, pos))
    cavity, maps["mouth_interior"] = mouth_interior(cut, points, pos)
    rgba = skin_colors(cut, points, pos, cavity, maps["mouth_interior"])
    fp_pos = {fp: np.asarray(r.get("position", r.get("point")), float) for fp, r in points.items()}
    fapu0 = fapu0_from_points(fp_pos)
    # the teeth are generated by fapreview (fapreview/face/teeth.py), not MakeHuman's; fitted inside
    # the mouth cavity from 2.2, 2.3 and MW0, each tooth kept 1.2 mm off the skin
    try:
        teeth = make_teeth(cut.verts, cut.faces, {fp: fp_pos[fp] for fp in ("2.2", "2.3")}, fapu0.MW0)
    except ValueError as err:
        raise BuildError(f"teeth: {err}") from None
    # the tongue (fapreview/face/tongue.py, generated too) lies inside the lower arch
    y_edge = (fp_pos["2.2"][1] + fp_pos["2.3"][1]) / 2 + LOWER_EDGE[0] * 1e-3
    tongue = make_tongue(teeth["lower_vertices"], y_edge, fapu0.MW0)
    for fp, point in tongue_points(tongue["vertices"], tongue["s"]).items():
        points[fp] = {"point": point, "mesh": "tongue", "uncertain": False,
                      "how": TONGUE_POINT_HOW[fp]}
    maps["brow"] = brow_tint(points, cut.verts)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_arrays(out_dir / "head.npz", cut, rgba, maps, eyes, teeth, tongue)
    from PIL import Image

    tex = Image.open(io.BytesIO(geoms["_texture"]["png"].tobytes())).convert("RGB").resize((512, 512))
    tex.save(out_dir / "eye_texture.png", optimize=True)
    doc = asset_document(cut, wheel_name, fapu0, extras, eyes, points)
    (out_dir / "feature_points.json").write_text(dumps(doc), "utf-8")
    print(f"wrote {out_dir} ({len(cut.keep)} vertices, {len(cut.faces)} triangles)")
    for k, v in fapu0.as_dict().items():
        print(f"  {k} = {v * 1000:.2f} mm")


TONGUE_POINT_HOW = {
    "6.1": "front-most vertex of the generated tongue (its tip)",
    "6.2": "highest vertex of the generated tongue's section half-way along it (the body's top)",
    "6.3": "most lateral (+x) vertex of the generated tongue's section a third of the way back",
    "6.4": "most lateral (-x) vertex of the generated tongue's section a third of the way back",
}


def cut_head(body: dict) -> Cut:
    """The cut: the edge loop round the neck through the front midline vertex nearest NECK_CUT_Y,
    so that the neck ends in a clean ring; everything above it is kept (a flood from the crown)."""
    pos = body["pos"]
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
    return Cut(topo, keep, local, local[triangulate(quads)], pos[keep])


def attach_points(points: dict, cut: Cut, pos: np.ndarray) -> None:
    """Each skin feature point's vertex in the cut head, and its position."""
    for fp, rec in points.items():
        if "source_vertex" in rec:
            if cut.local[rec["source_vertex"]] < 0:
                raise BuildError(f"feature point {fp} (v{rec['source_vertex']}) is below the neck cut")
            rec["vertex"] = int(cut.local[rec["source_vertex"]])
            rec["position"] = [float(c) for c in pos[rec["source_vertex"]]]


def deformation_maps(units: dict, cut: Cut, points: dict) -> dict[str, np.ndarray]:
    """The per-vertex maps the deformation uses, derived from the CC0 units."""
    keep = cut.keep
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
    return {"jaw": jaw, "lid_upper_left": lid_l, "lid_upper_right": lid_r, "corner_puller": cp}


def contact_maps(extras: dict, cut: Cut, pos: np.ndarray) -> dict[str, np.ndarray]:
    """Contact arcs: the innermost lip loop (+1 upper arc, -1 lower arc, 0 at the two corners) and
    each eye's lid-margin loop (+1 upper lid, -1 lower lid, 0 at the corners), for the
    deformation's ordering guards (the upper lip never below the lower one, nor lid below lid)."""
    n, local = len(cut.keep), cut.local
    lip_loop = extras["lip_inner_loop"]
    c_l, c_r = max(lip_loop, key=lambda k: pos[k, 0]), min(lip_loop, key=lambda k: pos[k, 0])
    # the loop starts at 2.2 and leaves towards +x along the upper arc, reaches the left corner,
    # comes back along the lower arc through 2.3 to the right corner and up to 2.2
    i_l, i_r = lip_loop.index(c_l), lip_loop.index(c_r)
    contact = np.zeros(n)
    for i, k in enumerate(lip_loop):
        if k in (c_l, c_r):
            continue
        contact[local[k]] = 1.0 if (i < i_l or i > i_r) else -1.0
    out = {"lip_contact": contact, "lip_outer": loop_arcs(extras["lip_outer_loop"], cut, pos)}
    for side in ("left", "right"):
        out[f"lid_margin_{side}"] = loop_arcs(extras[f"lid_loop_{side}"], cut, pos)
    return out


def loop_arcs(loop: list[int], cut: Cut, pos: np.ndarray) -> np.ndarray:
    """+1 on a closed loop's upper arc, -1 on its lower arc (split by the chord between its two
    most lateral vertices, which get 0), 0 off the loop."""
    ends = (max(loop, key=lambda k: pos[k, 0]), min(loop, key=lambda k: pos[k, 0]))
    a, b = pos[ends[0]], pos[ends[1]]
    m = np.zeros(len(cut.keep))
    for k in loop:
        if k not in ends:
            chord = a[1] + (pos[k, 0] - a[0]) / (b[0] - a[0]) * (b[1] - a[1])
            m[cut.local[k]] = 1.0 if pos[k, 1] > chord else -1.0
    return m


def mouth_interior(cut: Cut, points: dict, pos: np.ndarray) -> tuple[set[int], np.ndarray]:
    """The mouth interior: a flood from inside the lips, walled by the innermost lip loop; as
    hm08 vertices and as a mask over the head's vertices."""
    inner = set(cut.topo.ring(points["2.2"]["source_vertex"]))
    v22 = points["2.2"]["source_vertex"]
    behind = [k for k in cut.topo.nb[v22] if k not in inner and pos[k, 2] < pos[v22, 2]]
    cavity = cut.topo.flood(behind, inner, _kept(cut))
    if len(cavity) > 2000:
        raise BuildError(f"the mouth interior flood reached {len(cavity)} vertices: the lips are not closed")
    cav = np.zeros(len(cut.keep), bool)
    cav[cut.local[list(cavity)]] = True
    return cavity, cav


def _kept(cut: Cut) -> np.ndarray:
    allowed = np.zeros(N_BODY, bool)
    allowed[cut.keep] = True
    return allowed


def skin_colors(cut: Cut, points: dict, pos: np.ndarray, cavity: set[int], cav: np.ndarray) -> np.ndarray:
    """RGBA per vertex: skin, lips (inside the outer lip loop), brows (painted), dark cavity."""
    n, local, verts = len(cut.keep), cut.local, cut.verts
    colors = np.tile(np.array(SKIN_RGB), (n, 1))
    outer_ring = cut.topo.ring(points["8.1"]["source_vertex"])
    lips = cut.topo.flood([points["2.2"]["source_vertex"], points["2.3"]["source_vertex"]],
                          set(outer_ring), _kept(cut)) - cavity
    lipmask = np.zeros(n)
    lipmask[local[list(lips | set(outer_ring))]] = 1.0
    lipmask[local[list(outer_ring)]] = 0.5
    colors = colors * (1 - lipmask[:, None]) + np.array(LIP_RGB) * lipmask[:, None]
    brow = brow_tint(points, verts)
    colors = colors * (1 - brow[:, None]) + np.array(BROW_RGB) * brow[:, None]
    v22 = points["2.2"]["source_vertex"]
    depth = smoothstep(-(verts[:, 2] - pos[v22, 2]), 0.004, 0.030)[:, None]  # darker deeper in
    lining = np.array(MUCOSA_RGB) * (1 - depth) + np.array(CAVITY_RGB) * depth
    inside = cav.astype(float)[:, None]
    colors = colors * (1 - inside) + lining * inside
    return np.c_[np.round(colors * 255), np.full(n, 255)].astype(np.uint8)


def brow_tint(points: dict, verts: np.ndarray) -> np.ndarray:
    """How much brow colour each vertex takes: a band along the polyline 4.1-4.3-4.5 (4.2-4.4-4.6),
    3 mm below to 4 mm above it in y, narrowing towards the outer end; only on the front of the face."""
    brow = np.zeros(len(verts))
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
    return brow * 0.85


def write_arrays(path: Path, cut: Cut, rgba: np.ndarray, maps: dict[str, np.ndarray], eyes: dict,
                 teeth: dict[str, np.ndarray], tongue: dict[str, np.ndarray]) -> None:
    f32 = np.float32

    def part(prefix: str, arrays: dict[str, np.ndarray]) -> dict[str, Any]:
        return {f"{prefix}_{k}": (a if a.dtype.kind in "iu" else a.astype(f32)) for k, a in arrays.items()}

    gums = {k.replace("_gum_", "_"): a for k, a in teeth.items() if "_gum_" in k}
    crowns = {k: a for k, a in teeth.items() if "_gum_" not in k}
    np.savez_compressed(
        path,
        vertices=cut.verts.astype(f32), faces=cut.faces.astype(np.int32),
        normals=vertex_normals(cut.verts, cut.faces).astype(f32), colors=rgba,
        source_index=cut.keep.astype(np.int32),
        map_jaw=maps["jaw"].astype(f32), map_lid_upper_left=maps["lid_upper_left"].astype(f32),
        map_lid_upper_right=maps["lid_upper_right"].astype(f32), map_mouth_interior=maps["mouth_interior"],
        map_corner_puller=maps["corner_puller"].astype(f32), map_lip_contact=maps["lip_contact"].astype(f32),
        map_lid_margin_left=maps["lid_margin_left"].astype(f32),
        map_lid_margin_right=maps["lid_margin_right"].astype(f32),
        map_lip_outer=maps["lip_outer"].astype(f32), map_brow=maps["brow"].astype(f32),
        **{f"eye_{s}_{k}": (eyes[s][k].astype(np.int32) if k == "faces" else eyes[s][k].astype(f32))
           for s in ("left", "right") for k in ("vertices", "uv", "faces", "centre")},
        **part("teeth", crowns), **part("gums", gums), **part("tongue", tongue),
    )


def asset_document(cut: Cut, wheel_name: str, fapu0: Fapu0, extras: dict, eyes: dict, points: dict) -> dict:
    """``feature_points.json``: provenance, FAPU0, pivots, what each map is, and the points."""
    return {
        "format": "fapreview head 1",
        "axes": "metres; MPEG-4 neutral-face axes: +x the face's own left, +y up, +z forward (gaze)",
        "source": {"file": str(ZAE), "md5": ZAE_MD5, "vertices_in_source": N_BODY,
                   "kept": f"the {len(cut.keep)} vertices (head and neck) above the edge loop round the neck "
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
                 "lip_outer": "the edge loop through 8.1 (the lips' outer contour): +1 upper arc, -1 lower "
                              "arc (split by the chord between its corners), 0 corners and elsewhere",
                 "brow": "the painted brow band's weight (0-1): 3 mm below to 4 mm above the polyline "
                         "4.1-4.3-4.5 (4.2-4.4-4.6), narrowing outwards; fapreview's choice, drawn by eye",
                 "lid_margin_left/right": "lid-margin loop: +1 upper lid, -1 lower lid (split by the "
                                          "chord between the eye's corners), 0 corners and elsewhere"},
        "teeth": "teeth_upper_* (fixed to the skull) and teeth_lower_* (move with the jaw): generated "
                 "by fapreview/face/teeth.py, not from MakeHuman: 7 crowns a side per arch (rounded boxes "
                 "shaped by eye into incisors, canine, premolars, molars) on a U-shaped curve sized from "
                 "MW0, behind the inner lip contour (2.2, 2.3), each tooth at least 1.2 mm inside the mouth "
                 "cavity; sizes are the textbook-like table in teeth.py, shapes and colours chosen by eye",
        "gums": "gums_upper_* / gums_lower_*: a scalloped collar round each tooth's neck "
                "(fapreview/face/gums.py), moving with its arch; shape and colour chosen by eye",
        "tongue": "tongue_*: generated by fapreview/face/tongue.py inside the lower arch (its width the "
                  "space between the lower teeth, its top 2.5 mm below the lower incisors' edges); moves "
                  "with the jaw and with FAPs 43-47; shape and colour chosen by eye, not measured",
        "unsupported": {"9.8-9.11": "the teeth are two generated rigid arches "
                        "without feature points",
                        "10.x": "ears not rigged", "pupils": "iris and pupil are a texture"},
        "feature_points": dict(sorted(points.items(), key=lambda kv: [int(x) for x in kv[0].split(".")])),
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE / "makehuman")
    ap.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()) / "fapreview-build-head")
    args = ap.parse_args(argv)
    build(args.out, args.cache)


if __name__ == "__main__":
    main()
