"""Helpers shared by the face tests (a plain module: conftest files are not for importing)."""

from __future__ import annotations

import math

import numpy as np

from fapreview.face.render import FOV_DEGREES, camera_pose

SIZE = 256


def project(head, point, view="front", size=SIZE):
    """Pixel (col, row) of a 3-D point, with the camera of ``render.camera_pose``."""
    pose = camera_pose(head, view)
    p = np.linalg.inv(pose) @ np.r_[point, 1.0]
    f = (size / 2) / math.tan(math.radians(FOV_DEGREES) / 2)
    return int(round(size / 2 + f * p[0] / -p[2])), int(round(size / 2 - f * p[1] / -p[2]))


def face_normals(faces, v):
    """Unit normals of the triangles ``faces`` over the vertices ``v``."""
    n = np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-15)


def visible_triangles(head, rig):
    """Triangles an expert can see: not the mouth's inside, not behind an eyeball (inside the
    ball's radius)."""
    f = head.faces
    hidden = np.asarray(head.maps["mouth_interior"])[f].max(1) > 0
    centre = head.vertices[f].mean(1)
    for side, eye in head.eyes.items():
        hidden |= np.linalg.norm(centre - eye.centre, axis=1) < rig.eye_guard[side][2] + 0.0005
    return ~hidden
