"""A missing or corrupt head asset, or a feature-point file naming a vertex the mesh lacks, gives
one clear error naming the file; the committed asset matches its description."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from fapreview.core.errors import FapreviewError
from fapreview.face.errors import MeshError
from fapreview.face.mesh import DEFAULT_MESH_DIR, head_info, load_head


@pytest.fixture
def copy(tmp_path):
    d = tmp_path / "head"
    shutil.copytree(DEFAULT_MESH_DIR, d)
    return d


def test_default_head(head):
    assert head.n_vertices == 4242
    assert set(head.eyes) == {"left", "right"}
    info = head_info(head)
    assert info["licence"] == "MakeHuman (CC0), from assimp's test models"
    f = head.fapu0
    # plausible adult proportions, millimetres
    assert 7 < f.IRISD0 * 1000 < 13 and 50 < f.ES0 * 1000 < 70 and 15 < f.MNS0 * 1000 < 25
    assert 40 < f.MW0 * 1000 < 60 and 35 < f.ENS0 * 1000 < 60


def test_feature_points_are_on_their_side_and_documented(head):
    for name, fp in head.points.items():
        assert fp.how, name
        group, idx = (int(x) for x in name.split("."))
        x = fp.position[0]
        if name in ("2.1", "2.2", "2.3", "2.10", "8.1", "8.2", "9.3", "9.15", "7.1"):
            assert abs(x) < 1e-4, name
        elif group in (2, 3, 4, 5, 8, 9) and name not in ("3.8", "3.12", "3.11", "3.7"):
            # face's left is +x: 2.4/2.6/2.8 and the odd points of groups 3-9 (3.1, 4.1, 8.3...)
            left = idx % 2 == 0 if group == 2 else idx % 2 == 1
            assert np.sign(x) == (1 if left else -1), name
    assert head.point("3.11")[0] > 0 and head.point("3.8")[0] < 0  # inner corners
    assert head.point("3.7")[0] > head.point("3.11")[0]  # left eye's outer corner is further left


def test_missing_directory():
    with pytest.raises(MeshError, match="not found"):
        load_head("/nonexistent/head")


def test_missing_mesh_file(copy):
    (copy / "head.npz").unlink()
    with pytest.raises(MeshError, match="head mesh missing"):
        load_head(copy)


def test_corrupt_mesh_file(copy):
    (copy / "head.npz").write_bytes(b"PK\x03\x04 this is not a zip")
    with pytest.raises(MeshError, match="not a readable head mesh"):
        load_head(copy)


def test_mesh_with_bad_faces(copy):
    with np.load(copy / "head.npz") as z:
        arrays = dict(z)
    arrays["faces"][0, 0] = 10**6
    np.savez(copy / "head.npz", **arrays)
    with pytest.raises(MeshError, match="faces index vertices outside"):
        load_head(copy)


def test_feature_point_naming_an_unknown_vertex(copy):
    doc = json.loads((copy / "feature_points.json").read_text())
    doc["feature_points"]["4.1"]["vertex"] = 99999
    (copy / "feature_points.json").write_text(json.dumps(doc))
    with pytest.raises(MeshError, match=r"4\.1 names vertex 99999"):
        load_head(copy)


def test_feature_point_file_for_another_mesh(copy):
    doc = json.loads((copy / "feature_points.json").read_text())
    doc["feature_points"]["4.1"]["vertex"] = 5
    (copy / "feature_points.json").write_text(json.dumps(doc))
    with pytest.raises(MeshError, match="another mesh"):
        load_head(copy)


def test_corrupt_feature_point_file(copy):
    (copy / "feature_points.json").write_text("{not json")
    with pytest.raises(MeshError, match="not valid JSON"):
        load_head(copy)


def test_missing_fapu_point(copy):
    doc = json.loads((copy / "feature_points.json").read_text())
    del doc["feature_points"]["9.15"]
    (copy / "feature_points.json").write_text(json.dumps(doc))
    with pytest.raises(FapreviewError, match="9.15"):
        load_head(copy)


def test_another_head_without_optional_maps_still_deforms(copy):
    """A laboratory's head with only vertices, faces and points: the jaw map is guessed."""
    from fapreview.face.pose import deform
    from fapreview.face.rig import build_rig, unsupported_faps

    with np.load(copy / "head.npz") as z:
        arrays = {k: z[k] for k in ("vertices", "faces")}
    np.savez(copy / "head.npz", **arrays)
    head = load_head(copy)
    rig = build_rig(head)
    pose = deform(rig, {3: 300, 31: 200, 19: 500}, warn=False)
    assert np.isfinite(pose.skin).all()
    assert 23 in unsupported_faps({23: 1000}, head)  # no eyeballs in this copy
