"""Simple generated teeth: two arches of rounded boxes fitted inside a head's mouth cavity.

MakeHuman's hm08 mesh as exported in ``human.zae`` has no teeth (its helper teeth are not in the
export), so an open mouth shows only the dark cavity. ``meshes/build_head.py`` calls
:func:`make_teeth` once and stores the two arches in ``head.npz`` (``teeth_{upper,lower}_*``);
this module is pure numpy (no OpenGL) and is not used at run time except for :func:`clearance`
in the tests. Heads without teeth arrays simply have none.

How the arches are made (all sizes from the head's own points, so another head with the same
feature points gets arches of its own size):

* a U-shaped curve in the occlusal plane, ``z = z0 - D (|x| / W)^2.2``: ``z0`` just behind the
  upper lip's inner wall on the midline (the cavity's front-most wall over the incisors' height,
  minus a clearance), half-width ``W = 0.55 MW0``, depth ``D = 0.85 MW0``;
* seven teeth a side per arch (central and lateral incisor, canine, two premolars, two molars),
  with textbook proportions of width, labial-lingual thickness and crown height, scaled so that
  they fill the curve; each tooth is a superellipsoid (a rounded box) whose labial face is
  tangent to the curve, shaped into its kind's crown (:func:`shape_crown`: incisors thin to a
  blade, the canine to a point, premolars and molars bulge), by eye;
* the upper incisors' edges 2.5 mm below the lips' contact line (so they show under the upper lip
  when the jaw drops), the lower incisors' edges 2 mm higher, behind the upper ones (overbite and
  overjet), the lower arch being the upper curve moved inward by the upper teeth's thickness;
* then every tooth is checked against the skin: each of its vertices must lie at least
  ``CLEARANCE`` inside the mouth (on the air side of the nearest skin triangle); a tooth that does
  not is moved inward along the arch's normal in 0.25 mm steps until it does;
* the colour is enamel, yellower at the neck and greyer at the edge, that darkens towards the
  back of the mouth and at each tooth's sides (pyrender casts no shadows, so molars lit like
  incisors would glow, and neighbours would merge); the gums round them are ``gums.py``'s.

The renderer draws the teeth only while the lips are parted (``Pose.mouth_open`` above 0.5 mm):
the closed lips of the mesh leave a hairline slit through which the teeth would otherwise show
as a white line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gums import gum_arch
from .mesh import vertex_normals

TEETH_RGB = (0.86, 0.84, 0.77)
#: Enamel colours from the neck to the biting edge: yellower at the gum, greyer and bluer at the
#: thin edge (chosen by eye to read as enamel under the renderer's lights, not measured).
NECK_RGB = (0.80, 0.74, 0.60)
EDGE_RGB = (0.78, 0.80, 0.82)
#: Least distance (metres) from any tooth vertex to the skin, on the mouth's air side.
CLEARANCE = 0.0012
#: (width, thickness, height) in mm of the upper and lower teeth from the midline backwards.
UPPER = ((8.5, 4.0, 10.5), (6.5, 4.0, 9.0), (7.5, 5.5, 10.0), (7.0, 7.5, 8.0), (6.5, 7.5, 7.5),
         (10.0, 9.5, 7.0), (9.0, 9.0, 6.5))
LOWER = ((5.0, 4.0, 9.0), (5.5, 4.0, 9.0), (6.5, 5.5, 10.0), (7.0, 7.0, 8.0), (7.0, 7.5, 7.5),
         (11.0, 9.5, 7.0), (10.5, 9.0, 6.5))
#: Edge heights (mm, relative to the lips' contact line): upper teeth's lowest point, lower
#: teeth's highest point.
UPPER_EDGE = (-2.5, -2.2, -2.5, -1.7, -1.5, -1.1, -0.9)
LOWER_EDGE = (-0.5, -0.5, -0.8, -1.4, -1.4, -1.4, -1.4)
#: How far (mm) the lower arch's labial curve lies inside the upper one, per upper tooth.
LOWER_INSET = (4.5, 4.5, 6.0, 4.0, 3.0, 3.0, 3.0)
ARCH_POWER = 2.2
#: Superellipsoid exponent of a crown's cross-section (0.3 was a box; 1 is an ellipsoid).
TOOTH_EXPONENT = 0.55
#: The teeth of one side of an arch: (centre, tangent, outward normal, half-extents) each.
Placed = list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]


# ----------------------------------------------------------------------------------- geometry
def closest_points(points: np.ndarray, tri: np.ndarray, chunk: int = 128) -> tuple[np.ndarray, np.ndarray]:
    """For each point, the closest point on any of the triangles ``tri`` (t, 3, 3) and the index
    of that triangle (Ericson's region test, vectorised)."""
    best_q = np.empty_like(points)
    best_t = np.empty(len(points), int)
    centroid = tri.mean(1)
    radius = np.linalg.norm(tri - centroid[:, None], axis=2).max(1)
    corners = tri.reshape(-1, 3)
    for s in range(0, len(points), chunk):
        pts = points[s:s + chunk]
        # cull: a triangle farther from every point than each point's nearest corner cannot win
        mid = pts.mean(0)
        spread = np.linalg.norm(pts - mid, axis=1).max()
        d_corner = np.linalg.norm(pts[:, None] - corners[None], axis=2).min(1)
        lower = np.linalg.norm(centroid - mid, axis=1) - radius - spread
        keep = np.nonzero(lower <= d_corner.max())[0]
        t3 = tri[keep]
        a, b, c = t3[:, 0], t3[:, 1], t3[:, 2]
        ab, ac = b - a, c - a
        p = pts[:, None, :]
        ap, bp, cp = p - a, p - b, p - c
        d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
        d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
        d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
        va = d3 * d6 - d5 * d4
        vb = d5 * d2 - d1 * d6
        vc = d1 * d4 - d3 * d2
        denom = np.where(np.abs(va + vb + vc) < 1e-30, 1e-30, va + vb + vc)
        v = vb / denom
        w = vc / denom
        q = a + v[..., None] * ab + w[..., None] * ac  # inside the face
        with np.errstate(divide="ignore", invalid="ignore"):
            # edges
            t_ab = d1 / (d1 - d3)
            t_ac = d2 / (d2 - d6)
            t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        m = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        q = np.where(m[..., None], a + t_ab[..., None] * ab, q)
        m = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        q = np.where(m[..., None], a + t_ac[..., None] * ac, q)
        m = (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)
        q = np.where(m[..., None], b + t_bc[..., None] * (c - b), q)
        # vertices
        q = np.where(((d1 <= 0) & (d2 <= 0))[..., None], a, q)
        q = np.where(((d3 >= 0) & (d4 <= d3))[..., None], b, q)
        q = np.where(((d6 >= 0) & (d5 <= d6))[..., None], c, q)
        dist = np.linalg.norm(p - q, axis=-1)
        j = np.argmin(dist, axis=1)
        best_t[s:s + chunk] = keep[j]
        best_q[s:s + chunk] = q[np.arange(len(j)), j]
    return best_q, best_t


def clearance(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray,
              near: np.ndarray | None = None) -> np.ndarray:
    """Signed distance of each point to the skin: positive on the side the nearest triangle's
    normal points to (outside the flesh: in the air of the mouth), negative inside the flesh.
    ``near``, optional, limits the triangles searched (a boolean mask over ``faces``)."""
    f = faces if near is None else faces[near]
    tri = vertices[f]
    q, t = closest_points(points, tri)
    n = np.cross(tri[t, 1] - tri[t, 0], tri[t, 2] - tri[t, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    d = points - q
    return np.linalg.norm(d, axis=1) * np.sign((d * n).sum(1) + 1e-15)


def rounded_box(half: np.ndarray, rings: int = 8, segments: int = 12, exponent: float = 0.3
                ) -> tuple[np.ndarray, np.ndarray]:
    """A superellipsoid with half-extents ``half`` (u, v, w), poles along v: a box with rounded
    edges; triangles wound outwards."""
    lat = np.linspace(-np.pi / 2, np.pi / 2, rings + 2)[1:-1]
    lon = np.linspace(-np.pi, np.pi, segments, endpoint=False)

    def f(x):
        return np.sign(x) * np.abs(x) ** exponent

    cl, sl = np.cos(lat)[:, None], np.sin(lat)[:, None]
    u = f(cl) * f(np.cos(lon))[None, :]
    w = f(cl) * f(np.sin(lon))[None, :]
    v = np.broadcast_to(f(sl), u.shape)
    body = np.stack([u, v, w], -1).reshape(-1, 3)
    verts = np.vstack([[0.0, -1.0, 0.0], body, [0.0, 1.0, 0.0]]) * half
    faces = []
    S = segments
    for j in range(S):
        faces.append((0, 1 + j, 1 + (j + 1) % S))
    for i in range(rings - 1):
        for j in range(S):
            a, b = 1 + i * S + j, 1 + i * S + (j + 1) % S
            c, d = a + S, b + S
            faces += [(a, c, b), (b, c, d)]
    top = len(verts) - 1
    base = 1 + (rings - 1) * S
    for j in range(S):
        faces.append((top, base + (j + 1) % S, base + j))
    triangles = np.array(faces, np.int32)
    # wind outwards (positive volume)
    tri = verts[triangles]
    vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum()
    if vol < 0:
        triangles = triangles[:, ::-1].copy()
    return verts, triangles


# ------------------------------------------------------------------------------------- arches
def _curve(z0: float, half_width: float, depth: float, n: int = 600) -> tuple[np.ndarray, np.ndarray]:
    """Points (x, z) of the left half of the arch from the midline backwards, and outward normals."""
    x = half_width * np.linspace(0.0, 1.0, n) ** 0.7  # denser at the front
    z = z0 - depth * (x / half_width) ** ARCH_POWER
    pts = np.c_[x, z]
    tan = np.gradient(pts, axis=0)
    tan /= np.linalg.norm(tan, axis=1, keepdims=True)
    normal = np.c_[-tan[:, 1], tan[:, 0]]  # (dx, dz) -> outward: +z at the midline
    return pts, normal


def _arc_length(pts: np.ndarray) -> np.ndarray:
    return np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]


def _place(pts: np.ndarray, normal: np.ndarray, table: tuple[tuple[float, float, float], ...],
           edges: tuple[float, ...], y_contact: float, upper: bool, length: float,
           gap: float = 0.00025) -> Placed:
    """Teeth of one side along the curve: list of (centre, tangent, normal, half-extents)."""
    s = _arc_length(pts)
    widths = np.array([t[0] for t in table]) * 1e-3
    scale = length / widths.sum()
    out = []
    start = 0.0
    for (w, thick, height), edge in zip(table, edges, strict=True):
        w = w * 1e-3 * scale
        mid = start + w / 2
        start += w
        px = np.interp(mid, s, pts[:, 0])
        pz = np.interp(mid, s, pts[:, 1])
        nx = np.interp(mid, s, normal[:, 0])
        nz = np.interp(mid, s, normal[:, 1])
        nrm = np.array([nx, 0.0, nz]) / np.hypot(nx, nz)
        tan = np.array([nrm[2], 0.0, -nrm[0]])  # along the arch, away from the midline
        h = height * 1e-3
        y_edge = y_contact + edge * 1e-3
        cy = y_edge + h / 2 if upper else y_edge - h / 2
        t = thick * 1e-3
        centre = np.array([px, cy, pz]) - nrm * t / 2
        out.append((centre, tan, nrm, np.array([w / 2 - gap, h / 2, t / 2])))
    return out


def _tooth_mesh(centre: np.ndarray, tan: np.ndarray, nrm: np.ndarray, half: np.ndarray, kind: int = 3,
                upper: bool = True) -> tuple[np.ndarray, np.ndarray]:
    v, f = rounded_box(half, rings=10, segments=14, exponent=TOOTH_EXPONENT)
    v = shape_crown(v, half, kind, upper)
    basis = np.stack([tan, [0.0, 1.0, 0.0], nrm])  # rows: u, v, w
    return v @ basis + centre, f


def edge_share(v: np.ndarray, half: np.ndarray, upper: bool) -> np.ndarray:
    """0 at a tooth's neck (the gum side), 1 at its biting edge, per vertex of its local mesh."""
    t = (v[:, 1] / half[1] + 1.0) / 2.0
    return 1.0 - t if upper else t


def shape_crown(v: np.ndarray, half: np.ndarray, kind: int, upper: bool) -> np.ndarray:
    """A rounded box shaped into a crown (local axes u along the arch, v up, w outward): incisors
    thin to a blade at the edge with the labial face kept flat, the canine narrows to a point,
    premolars and molars bulge in their middle. fapreview's own design by eye (not measured)."""
    e = edge_share(v, half, upper)
    out = v.copy()
    if kind <= 1:  # incisors
        su, sw = 0.84 + 0.16 * np.sqrt(e), 1.0 - 0.62 * e ** 1.4
    elif kind == 2:  # canine
        su, sw = 0.9 - 0.5 * e ** 2.2, 1.0 - 0.45 * e ** 1.6
    else:  # premolars and molars
        bulge = np.sin(np.pi * np.clip(e, 0.0, 1.0))
        su, sw = 0.86 + 0.14 * bulge, 0.86 + 0.14 * bulge
    out[:, 0] *= su
    out[:, 2] = v[:, 2] * sw + (1.0 - sw) * half[2] * 0.8  # the labial face stays on the arch
    return out


@dataclass(frozen=True)
class _Mouth:
    """The skin round the mouth that the teeth must stay inside."""

    vertices: np.ndarray
    faces: np.ndarray
    near: np.ndarray  # triangles within 6 cm of the lip contact (for the clearance test)
    y_contact: float  # height of the lips' contact line
    z_lip: float  # the inner lip contour's front on the midline

    def clearance(self, points: np.ndarray) -> np.ndarray:
        return clearance(points, self.vertices, self.faces, self.near)


def make_teeth(vertices: np.ndarray, faces: np.ndarray, points: dict[str, np.ndarray],
               mw0: float) -> dict[str, np.ndarray]:
    """The two arches for a head: ``{upper,lower}_{vertices,faces,normals,colors}``, and the gums
    round each (``{upper,lower}_gum_*``, see ``gums.py``).

    ``points`` needs 2.2 and 2.3 (the inner lip contour's midline points, whose mean height is
    the contact line); ``mw0`` is the head's mouth width FAPU. Raises ValueError when a tooth
    cannot be fitted inside the mouth."""
    p22, p23 = np.asarray(points["2.2"], float), np.asarray(points["2.3"], float)
    centre = (p22 + p23) / 2
    near = np.linalg.norm(vertices[faces].mean(1) - centre, axis=1) < 0.06
    mouth = _Mouth(vertices, faces, near, (p22[1] + p23[1]) / 2, min(p22[2], p23[2]))
    z0 = _front_of_arch(mouth)
    upper, lower = _arches(z0, mw0, mouth.y_contact)
    out: dict[str, np.ndarray] = {}
    for name, teeth in (("upper", upper), ("lower", lower)):
        v, f, colors, placed = _arch_mesh(name, teeth, mouth, z0, mw0)
        out[f"{name}_vertices"] = v
        out[f"{name}_faces"] = f
        out[f"{name}_normals"] = vertex_normals(v, f)
        out[f"{name}_colors"] = colors
        out.update({f"{name}_gum_{k}": a for k, a in gum_arch(placed, name == "upper").items()})
    return out


def _front_of_arch(mouth: _Mouth) -> float:
    """z0: the front-most possible labial face, just behind the upper lip's inner wall on the
    midline over the incisors' height (found by probing backwards from the lip contact)."""
    h = UPPER[0][2] * 1e-3
    y_edge = mouth.y_contact + UPPER_EDGE[0] * 1e-3
    probe_y = np.linspace(y_edge, y_edge + h, 8)
    for z in np.arange(mouth.z_lip, mouth.z_lip - 0.02, -0.00025):
        pts = np.c_[np.zeros_like(probe_y), probe_y, np.full_like(probe_y, z)]
        if mouth.clearance(pts).min() >= CLEARANCE:
            return float(z)
    raise ValueError("no room for teeth behind the upper lip")


def _arches(z0: float, mw0: float, y_contact: float) -> tuple[Placed, Placed]:
    """The upper and lower teeth of the left side: the upper ones along the U-shaped curve, the
    lower ones along that curve moved inward by LOWER_INSET (interpolated along it)."""
    up_pts, up_n = _curve(z0, 0.55 * mw0, 0.85 * mw0)
    s_up = _arc_length(up_pts)
    up_len = s_up[-1]
    upper = _place(up_pts, up_n, UPPER, UPPER_EDGE, y_contact, True, up_len)
    anchors = np.cumsum([0.0] + [t[0] for t in UPPER])
    anchors = (anchors[:-1] + anchors[1:]) / 2 / anchors[-1] * up_len
    inset = np.interp(s_up, anchors, np.array(LOWER_INSET) * 1e-3)
    lo_pts = up_pts - up_n * inset[:, None]
    lo_pts[0, 0] = 0.0
    lo_len = _arc_length(lo_pts)[-1] * 0.97
    lower = _place(lo_pts, up_n, LOWER, LOWER_EDGE, y_contact, False, lo_len)
    return upper, lower


def _arch_mesh(name: str, teeth: Placed, mouth: _Mouth, z0: float, mw0: float
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, Placed]:
    """One arch's vertices, triangles and colours: the left teeth and their mirror images, each
    fitted inside the mouth; and where each tooth ended (for the gums)."""
    vs, fs, cs = [], [], []
    placed: Placed = []
    offset = 0
    for side in (1.0, -1.0):
        flip = np.array([side, 1.0, 1.0])
        for kind, (centre, tan, nrm, half) in enumerate(teeth):
            v, f, e, fitted = _fit_tooth(name, centre * flip, tan * flip, nrm * flip, half, mouth, kind)
            placed.append((fitted, tan * flip, nrm * flip, half))
            if side < 0:
                f = f[:, ::-1]  # mirroring flips the winding
            vs.append(v)
            fs.append(f + offset)
            offset += len(v)
            cs.append(_tooth_colors(v, z0, mw0, e))
    return np.vstack(vs), np.vstack(fs).astype(np.int32), np.vstack(cs).astype(np.uint8), placed


def _fit_tooth(name: str, centre: np.ndarray, tan: np.ndarray, nrm: np.ndarray, half: np.ndarray,
               mouth: _Mouth, kind: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A tooth's mesh, moved inward along the arch's normal in 0.25 mm steps until every vertex
    keeps CLEARANCE from the skin; with each vertex's (share of the way to the biting edge, share
    of the way to its side) and the centre it ended at."""
    upper = name == "upper"
    local, _ = rounded_box(half, rings=10, segments=14, exponent=TOOTH_EXPONENT)
    where = np.c_[edge_share(local, half, upper), np.abs(local[:, 0]) / half[0]]
    for _ in range(60):
        v, f = _tooth_mesh(centre, tan, nrm, half, kind, upper)
        if mouth.clearance(v).min() >= CLEARANCE:
            return v, f, where, centre
        centre = centre - nrm * 0.00025
    raise ValueError(f"a {name} tooth at x = {centre[0] * 1000:.1f} mm does not fit inside the mouth")


def _tooth_colors(v: np.ndarray, z0: float, mw0: float, where: np.ndarray) -> np.ndarray:
    """Enamel from NECK_RGB to EDGE_RGB, darker towards the back of the mouth (no shadows in the
    renderer) and at each tooth's sides (so that neighbours read as separate teeth)."""
    depth_in = np.clip((z0 - v[:, 2]) / (0.6 * mw0), 0.0, 1.0)
    shade = 1.0 - 0.8 * depth_in ** 0.7
    mid = np.asarray(TEETH_RGB)
    t = np.clip(where[:, :1], 0.0, 1.0)
    rgb = np.where(t < 0.5, np.asarray(NECK_RGB) + (mid - NECK_RGB) * (2 * t),
                   mid + (np.asarray(EDGE_RGB) - mid) * (2 * t - 1))
    side = where[:, 1]
    rgb = rgb * (shade * (1.0 - 0.12 * side ** 4))[:, None]
    return np.c_[np.round(rgb * 255), np.full(len(v), 255)]
