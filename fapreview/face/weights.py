"""Per-vertex weights and motion directions of the skin FAPs, one builder per kind of zone.

Why several builders: one raised cosine per FAP is right for a nostril or a lip point, but a brow
raise must lift the whole forehead without folding it, a cheek lift must bunch the skin under the
lower lid rather than push it through, and a lid must slide over the eyeball rather than cut into
it. Where several FAPs of one feature line push along the same axis (the points of a lip, of a
brow) their zones are blended as a partition of unity (:func:`blend_family`), so that each
feature point still moves exactly as its own FAP says when its neighbours move too.
"""

from __future__ import annotations

import numpy as np

from .falloff import raised_cosine, smoothstep
from .featurepoints import brow_points
from .mesh import Head
from .regions import arc_height, contact_arc, side_ramp, side_ramp_width
from .zones import BROW_REACH, FOREHEAD_HEIGHT, LID_FOLLOWS_CHEEK, Zone

#: The most a cheek lift may compress the skin between the cheek and the lower lid (a share of
#: its neutral height; past ~1 it folds, and well before that it creases).
MAX_SQUASH = 0.6


def zone_weights(head: Head, zone: Zone, mk: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(raised-cosine envelope times mask, distance to the feature point) for one zone.

    A "corner" zone (lip corners) reaches further: where MakeHuman's corner-puller unit moves
    the skin (nasolabial region, cheek) its normalised magnitude is the envelope, cut smoothly
    to 0 at the zone's radius."""
    v = head.vertices
    p = head.point(zone.fp)
    delta = v - p
    delta[:, 0] *= zone.squash_x
    dist = np.linalg.norm(delta, axis=1)
    radius = zone.radius * getattr(head.fapu0, zone.scale)
    if zone.kind == "corner":
        env = raised_cosine(dist / (0.5 * head.fapu0.MW0))
        if "corner_puller" in head.maps:
            env = np.maximum(env, np.asarray(head.maps["corner_puller"]))
        env = env * (1.0 - smoothstep(dist, 0.7 * radius, radius))
    else:
        env = raised_cosine(dist / radius)
    return env * mk[zone.mask] * side_ramp(head, zone), dist


def blend_family(raw: list[tuple[np.ndarray, np.ndarray]]) -> list[np.ndarray]:
    """Weights of the FAPs of one family from their (envelope, distance) pairs: inverse-square
    distance shares that sum to 1 (exactly 1 at each member's own feature point), times the
    members' joint envelope."""
    env = np.stack([e for e, _ in raw])  # (k, n)
    dist = np.stack([d for _, d in raw])
    at_fp = dist < 1e-9
    inv = env / np.maximum(dist, 1e-9) ** 2
    inv[:, at_fp.any(0)] = at_fp[:, at_fp.any(0)].astype(float)
    total = inv.sum(0)
    phi = np.divide(inv, total, out=np.zeros_like(inv), where=total > 0)
    envelope = np.minimum(env.sum(0), 1.0)
    return [phi[i] * envelope for i in range(len(raw))]


def brow_weights(head: Head, side: str) -> dict[str, np.ndarray] | None:
    """Weights of one brow's three raise FAPs (by feature point), or None without 4.x points.

    Lateral: smoothstep hats between the inner, middle and outer points (a partition of unity
    along the brow: each point moves by exactly its own FAP, the brow between them follows
    smoothly). Vertical: 1 on the brow line (through the three points), 0 just above the upper
    lid's margin, and up the forehead a slow fall-off over FOREHEAD_HEIGHT x ES0, so that even a
    raise of 25 mm (560 ENS units) stretches the forehead instead of folding it."""
    names = brow_points(side)
    if not all(n in head.points for n in names):
        return None
    v = head.vertices
    sgn = 1.0 if side == "left" else -1.0
    ax = sgn * v[:, 0]
    pts = np.array([head.point(n) for n in names])
    xi, xm, xo = sgn * pts[:, 0]
    hats = {names[0]: 1.0 - smoothstep(ax, xi, xm), names[2]: smoothstep(ax, xm, xo)}
    hats[names[1]] = 1.0 - hats[names[0]] - hats[names[2]]
    y_brow = np.interp(ax, [xi, xm, xo], pts[:, 1])
    es = head.fapu0.ES0
    front = smoothstep(v[:, 2], pts[0, 2] - 0.11, pts[0, 2] - 0.05)  # not the back of the head
    lateral = 1.0 - smoothstep(ax, xo + 0.15 * es, xo + 0.45 * es)
    ramp = smoothstep(ax, -side_ramp_width(pts[0, 0]), side_ramp_width(pts[0, 0]))
    common = _brow_vertical(head, side, ax, y_brow) * front * lateral * ramp
    reach = BROW_REACH * es
    out = {}
    for n, h in hats.items():
        d = np.linalg.norm(v - head.point(n), axis=1)
        out[n] = np.clip(h, 0.0, 1.0) * common * (1.0 - smoothstep(d, 0.85 * reach, reach))
    return out


def _brow_vertical(head: Head, side: str, ax: np.ndarray, y_brow: np.ndarray) -> np.ndarray:
    """A brow raise's vertical profile: 1 on the brow line, down to 0 just above the upper lid's
    margin, and a slow fall-off up the forehead."""
    v = head.vertices
    sgn = 1.0 if side == "left" else -1.0
    u = v[:, 1] - y_brow
    up = 1.0 - smoothstep(u, 0.004, FOREHEAD_HEIGHT * head.fapu0.ES0)
    arc = contact_arc(head, f"lid_margin_{side}", +1.0)
    if arc is not None:
        y_lid = np.interp(ax, sgn * v[arc, 0][::int(sgn)], v[arc, 1][::int(sgn)])
    else:
        top = "3.1" if side == "left" else "3.2"
        y_lid = np.full(len(v), head.point(top)[1]) if top in head.points else y_brow - 0.012
    # below the brow line the skin down to the lid's fold is compressed evenly (half linear, half
    # smooth): a smoothstep squeezed its middle rows half as much again as the average, and they
    # folded when the brow came down onto a raised lid (anger-1's 4+5)
    lo, hi = y_lid + 0.0015, np.maximum(y_brow - 0.002, y_lid + 0.003)
    t = np.clip((v[:, 1] - lo) / (hi - lo), 0.0, 1.0)
    down = 0.7 * t + 0.3 * t * t * (3.0 - 2.0 * t)
    return np.where(u >= 0, up, down)


def cheek_weights(head: Head, zone: Zone, follows: float = LID_FOLLOWS_CHEEK, lift: float | None = None
                  ) -> np.ndarray:
    """Weight of a cheek lift (41/42): the cheek mass round 5.3/5.4 rises; the skin between it
    and the lower lid takes up the difference evenly (a linear profile, so it bunches but never
    folds while the lift stays below distance / (1 - LID_FOLLOWS_CHEEK)); the lower lid's margin
    rises by LID_FOLLOWS_CHEEK of the lift, the upper lid not at all. Below 5.3 the weight falls
    off over 0.55 ES0, sideways over 0.45 ES0."""
    v = head.vertices
    p = head.point(zone.fp)
    side = "left" if p[0] > 0 else "right"
    es = head.fapu0.ES0
    arc = contact_arc(head, f"lid_margin_{side}", -1.0)
    if arc is not None:
        y_lid = arc_height(head, arc, v[:, 0])
    else:
        low = "3.3" if side == "left" else "3.4"
        y_lid = np.full(len(v), head.point(low)[1] if low in head.points else p[1] + 0.012)
    y_lid = np.maximum(y_lid, p[1] + 0.004)
    t = (v[:, 1] - p[1]) / (y_lid - p[1])
    f = np.full(len(v), follows)
    if lift:
        # where the lid is nearer the cheek point (towards the eye's corners) it takes a larger share,
        # so that a lift of ``lift`` metres compresses the skin between them to no less than 40 %
        f = np.maximum(f, 1.0 - MAX_SQUASH * (y_lid - p[1]) / (1.25 * lift))
    below = raised_cosine((p[1] - v[:, 1]) / (0.55 * es))
    # half linear, half smoothstep: the bunched skin eases into the cheek and into the lid instead
    # of creasing where the profile's slope would jump (the dark line under the lids)
    tc = np.clip(t, 0.0, 1.0)
    between = 1.0 - (1.0 - f) * (0.5 * tc + 0.5 * tc * tc * (3.0 - 2.0 * tc))
    # above the lower lid's margin the share f fades out within 8 mm: the upper lid's margin (a
    # lid gap, 8.5 mm, above) stays, the canthi and the skin beside the eye rise a little with
    # the lower lid instead of tearing from it
    fade = np.full(len(v), 0.008)
    if lift and arc is not None:
        # beside the eye (past its corners) there is no upper lid to keep still: there the share
        # fades over a height that keeps the skin above the corner from folding
        ends = np.sort(v[arc, 0])[[0, -1]]
        out_of_eye = smoothstep(np.maximum(ends[0] - v[:, 0], v[:, 0] - ends[1]), -0.008, 0.006)
        fade = fade + out_of_eye * np.maximum(0.0, 2.5 * f * lift - 0.008)
    above = f * (1.0 - smoothstep(v[:, 1] - y_lid, 0.0, fade))
    vertical = np.where(t <= 0, below, np.where(t <= 1.0, between, above))
    lateral = raised_cosine(np.abs(v[:, 0] - p[0]) / (0.45 * es))
    front = smoothstep(v[:, 2], p[2] - 0.04, p[2] - 0.02)
    reach = 1.0 - smoothstep(np.linalg.norm(v - p, axis=1), 0.85 * zone.radius * es, zone.radius * es)
    return vertical * lateral * front * reach * side_ramp(head, zone)


def squeeze_weights(head: Head, zone: Zone, mk: dict[str, np.ndarray]) -> np.ndarray:
    """Weight of a brow squeeze (37/38): between the midline and the inner brow point it grows
    linearly from 0 (the skin between the brows is compressed evenly, never pushed across the
    midline, so squeezing both brows folds nothing), beyond the point a raised cosine; within the
    brow's mask, over a raised cosine in height."""
    v = head.vertices
    p = head.point(zone.fp)
    radius = zone.radius * getattr(head.fapu0, zone.scale)
    ax = np.sign(p[0]) * v[:, 0]
    px = abs(p[0])
    lateral = np.where(ax < px, np.clip(ax / px, 0.0, 1.0), raised_cosine((ax - px) / radius))
    height = raised_cosine(np.abs(v[:, 1] - p[1]) / radius)
    front = smoothstep(v[:, 2], p[2] - 0.04, p[2] - 0.02)
    reach = 1.0 - smoothstep(np.linalg.norm(v - p, axis=1), 0.85 * radius, radius)
    return lateral * height * front * reach * mk[zone.mask]


def lid_raise_weights(head: Head, side: str, closure: np.ndarray, mask: np.ndarray) -> np.ndarray | None:
    """Zone of a negative close_t_*_eyelid (raising the upper lid): the closure map is too narrow
    for it (the skin over the lid would fold into itself); here the weight falls linearly from 1
    at the margin to 0 just under the brow, across the lid's width as the closure map has it at
    the margin."""
    arc = contact_arc(head, f"lid_margin_{side}", +1.0)
    brow = brow_points(side)
    if arc is None or not all(b in head.points for b in brow):
        return None
    v = head.vertices
    x = v[:, 0]
    y_margin = arc_height(head, arc, x)
    bp = np.array([head.point(b) for b in brow])
    order = np.argsort(bp[:, 0])
    y_brow = np.interp(x, bp[order, 0], bp[order, 1]) - 0.002
    t = (v[:, 1] - y_margin) / np.maximum(y_brow - y_margin, 0.004)
    lateral = np.interp(x, v[arc, 0], closure[arc])
    # beyond the eye's corners the zone fades within 4 mm: np.interp holds the corner's value
    # out to any x, which carried the raise across the bridge of the nose as a seam
    lo, hi = v[arc, 0].min(), v[arc, 0].max()
    lateral = lateral * (1.0 - smoothstep(np.maximum(lo - x, x - hi), 0.0, 0.004))
    return np.clip(1.0 - t, 0.0, 1.0) * np.clip(lateral, 0.0, 1.0) * mask


def lid_directions(head: Head, side: str, sign: float) -> np.ndarray:
    """Per-vertex motion for a lid FAP: "down" (sign -1) or "up" projected onto the eyeball's
    tangent plane, scaled so that its vertical component is exactly 1 (the FAP's own measure)."""
    n = head.n_vertices
    d = np.tile([0.0, sign, 0.0], (n, 1))
    key = f"eye_{side}"
    if key not in head.pivots:
        return d
    r = head.vertices - head.pivots[key]
    r /= np.maximum(np.linalg.norm(r, axis=1, keepdims=True), 1e-12)
    t = d - (d * r).sum(1, keepdims=True) * r
    ty = np.abs(t[:, 1])
    ok = ty > 0.5
    t[ok] /= ty[ok, None]
    t[~ok] = d[~ok]
    return t


def smoothed(head: Head, w: np.ndarray, rounds: int = 3) -> np.ndarray:
    """A per-vertex field ((n,) or (n, k)) averaged with its neighbours' ``rounds`` times."""
    import scipy.sparse as sp

    f = head.faces
    n = head.n_vertices
    rows = np.r_[f[:, 0], f[:, 1], f[:, 2], f[:, 1], f[:, 2], f[:, 0]]
    cols = np.r_[f[:, 1], f[:, 2], f[:, 0], f[:, 0], f[:, 1], f[:, 2]]
    adj = sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    adj.data[:] = 1.0
    deg = np.asarray(adj.sum(1)).ravel()
    deg = deg[:, None] if w.ndim == 2 else deg
    for _ in range(rounds):
        w = 0.5 * w + 0.5 * (adj @ w) / np.maximum(deg, 1)
    return w


#: The share of the hollow under the lower lid (the tear trough: the skin behind the straight line
#: from the cheek point to the lid's margin) that a cheek lift of CHEEK_KNEE fills: the cheek's
#: fat rises into it, so the shadow there lessens instead of deepening (fapreview's choice by eye).
TROUGH_FILL = 0.8


def surface_lift_directions(head: Head, weight: np.ndarray, lift: float, sign: float,
                            side: str | None = None) -> np.ndarray:
    """Vertical motion that keeps the skin on its own surface: each vertex a zone of weight
    ``weight`` moves ``weight * lift`` up (``sign`` +1) goes to the neutral surface's depth at the
    height it reaches (the front-most skin there), so a lift of about ``lift`` slides the skin
    over the bone and keeps its shape; the vertical component is exactly 1. Lifted straight up,
    the rows under the lower lid (which face down there) turned further down as the lift
    compressed them: a dark band under the eye in every smile. With ``side``, the cheek's fat also
    fills TROUGH_FILL of the hollow under that eye's lower lid as it rises."""
    v = head.vertices
    d = np.tile([0.0, sign, 0.0], (head.n_vertices, 1))
    moving = np.nonzero(weight > 1e-3)[0]
    if not len(moving):
        return d
    depth = _front_depth(head, v[moving].min(0) - 0.03, v[moving].max(0) + 0.03)
    rise = np.maximum(weight[moving] * lift, 1e-4)
    x, y = v[moving, 0], v[moving, 1]
    here = depth(np.c_[x, y])
    target = depth(np.c_[x, y + sign * rise])
    if side is not None:
        target = target + TROUGH_FILL * np.clip(rise / lift, 0.0, 1.0) * _trough(head, depth, side, x, y + sign * rise)
    slope = (target - here) / rise
    # only skin on the front surface (not the lids' inside, not behind the ball) slides over it
    ok = np.isfinite(slope) & (np.abs(here - v[moving, 2]) < 0.0015)
    d[moving[ok], 2] = np.clip(slope[ok], -1.5, 1.5)
    return d


def _trough(head: Head, depth, side: str, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """How far (metres) the skin at (x, y) lies behind the straight line, down its column, from
    the cheek point's height to just under the lower lid's margin (0 outside that span)."""
    cheek = head.point("5.3" if side == "left" else "5.4")[1]
    arc = contact_arc(head, f"lid_margin_{side}", -1.0)
    if arc is None:
        return np.zeros(len(x))
    top = arc_height(head, arc, x) - 0.001
    z_lo, z_hi = depth(np.c_[x, np.full(len(x), cheek)]), depth(np.c_[x, top])
    t = (y - cheek) / np.maximum(top - cheek, 1e-4)
    chord = z_lo + np.clip(t, 0.0, 1.0) * (z_hi - z_lo)
    gap = np.nan_to_num(chord - depth(np.c_[x, y]))
    return np.where((t > 0) & (t < 1), np.maximum(gap, 0.0), 0.0)


#: The side (metres) of the square cells by which the depth's points meet only the triangles near
#: them (the same depths as against all triangles, in a tenth of the time).
DEPTH_CELL = 0.004


def _front_depth(head: Head, lo: np.ndarray, hi: np.ndarray):
    """A function giving z of the face's front-most skin at points (x, y) inside a box: the
    largest z where a vertical line (along z) meets a front-facing skin triangle (nan where none
    does)."""
    v, f = head.vertices, head.faces
    tri = v[f]
    n_z = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2]
    box = np.all((tri[:, :, :2].max(1) > lo[:2]) & (tri[:, :, :2].min(1) < hi[:2]), axis=1)
    tri = tri[(n_z > 0) & box & (tri[:, :, 2].max(1) > lo[2])]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    den = (b[:, 1] - c[:, 1]) * (a[:, 0] - c[:, 0]) + (c[:, 0] - b[:, 0]) * (a[:, 1] - c[:, 1])

    t_lo, t_hi = tri[:, :, :2].min(1), tri[:, :, :2].max(1)

    def depth(xy: np.ndarray) -> np.ndarray:
        # the points by cells of DEPTH_CELL, each cell against the triangles that overlap it
        out = np.full(len(xy), np.nan)
        cells = np.floor(xy / DEPTH_CELL).astype(np.int64)
        order = np.lexsort((cells[:, 0], cells[:, 1]))
        keys = cells[order]
        starts = np.r_[0, np.nonzero(np.any(np.diff(keys, axis=0) != 0, axis=1))[0] + 1, len(xy)]
        for s0, s1 in zip(starts[:-1], starts[1:], strict=True):
            idx = order[s0:s1]
            c_lo = keys[s0] * DEPTH_CELL
            near = np.nonzero(np.all((t_hi >= c_lo) & (t_lo <= c_lo + DEPTH_CELL), axis=1))[0]
            if not len(near):
                continue
            an, bn, cn, dn = a[near], b[near], c[near], den[near]
            for k0 in range(0, len(idx), 256):
                part = idx[k0:k0 + 256]
                p = xy[part, None, :]
                l1 = ((bn[:, 1] - cn[:, 1]) * (p[..., 0] - cn[:, 0])
                      + (cn[:, 0] - bn[:, 0]) * (p[..., 1] - cn[:, 1])) / dn
                l2 = ((cn[:, 1] - an[:, 1]) * (p[..., 0] - cn[:, 0])
                      + (an[:, 0] - cn[:, 0]) * (p[..., 1] - cn[:, 1])) / dn
                l3 = 1.0 - l1 - l2
                hit = (l1 >= 0) & (l2 >= 0) & (l3 >= 0)
                z = np.where(hit, l1 * an[:, 2] + l2 * bn[:, 2] + l3 * cn[:, 2], -np.inf)
                best = z.max(1)
                out[part] = np.where(np.isfinite(best), best, np.nan)
        return out

    return depth


def eye_slide_directions(head: Head, side: str, sign: float, base: np.ndarray | None = None) -> np.ndarray:
    """Vertical motion that turns into sliding over the eyeball (tangent) near it: tangent within
    3 mm of the ball, the plain axis from 10 mm on; only the lid and the skin just below it slide
    (the cheek further down, beside or below the ball, rises straight: sliding it over the ball's
    lower side turned a lift into a sideways shove that folded the skin under the eye corner)."""
    d = np.tile([0.0, sign, 0.0], (head.n_vertices, 1)) if base is None else base
    key = f"eye_{side}"
    if key not in head.pivots or side not in head.eyes:
        return d
    radius = head.eyes[side].radius
    r = np.linalg.norm(head.vertices - head.pivots[key], axis=1)
    b = 1.0 - smoothstep(r, radius + 0.003, radius + 0.010)
    low = "3.3" if side == "left" else "3.4"
    if low in head.points:
        y_lid = head.point(low)[1]
        b = b * smoothstep(head.vertices[:, 1], y_lid - 0.006, y_lid - 0.002)
    return d + b[:, None] * (lid_directions(head, side, sign) - d)
