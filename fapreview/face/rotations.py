"""Rigid turns of the head's parts: rotation matrices, a rotation about a centre, and the jaw's
angle for an open_jaw drop (used by the pose and by the limits that foresee it)."""

from __future__ import annotations

import math

import numpy as np

from .mesh import Head


def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def about(r: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """The 4x4 transform rotating by ``r`` about ``centre``."""
    tf = np.eye(4)
    tf[:3, :3] = r
    tf[:3, 3] = centre - r @ centre
    return tf


def jaw_angle(head: Head, drop: float) -> float:
    """The jaw rotation (radians about +x through the joint) that lowers 2.1 by ``drop`` metres.

    Opening rotates the chin down and back on a circle about the joint; MPEG-4 measures
    open_jaw as the chin's vertical displacement, so the angle is solved from it exactly.
    """
    if drop == 0:
        return 0.0
    r = head.point("2.1") - head.pivots["jaw"]
    ry, rz = r[1], r[2]
    radius = math.hypot(ry, rz)
    phi = math.atan2(rz, ry)
    # the chin cannot drop further than the circle's bottom
    target = min(max((ry - drop) / radius, -1.0), 1.0)
    return math.acos(target) - phi
