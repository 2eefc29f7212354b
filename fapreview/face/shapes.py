"""Geometry the face's parts are built and checked with, pure numpy: the closest point of a
triangle soup (for the teeth's clearance from the lips, the brows' strips on the skin) and a
rounded box (a tooth's crown, a gum's collar)."""

from __future__ import annotations

import numpy as np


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
