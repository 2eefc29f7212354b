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
