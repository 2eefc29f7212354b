"""Real tools for the engines' tests: the Khronos glTF validator (Node), a .glb read back with
pygltflib, three.js in headless Chromium, and the masks that compare its pictures with fapreview's."""

from __future__ import annotations

import base64
import io
import json
import os
import shutil
import subprocess
import tempfile
import threading
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from functools import partial
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import quote

import numpy as np
import pygltflib
from PIL import Image

from fapreview.core.generate import Options, Request, generate

ROOT = Path(__file__).resolve().parents[2]
NPM = ROOT / "tools" / "npm"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run",
                 "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]


# ---------------------------------------------------------------------------------------- store
#: What the approved store holds: request -> candidates approved (people's numbering), samples
#: rejected. Candidates 1-2 are surprise's two profiles, 3-4 joy's, 5.. depressed's.
APPROVED = ("1", "3", "5")
REJECTED = ("1/2",)
EXPORT_ARGS = ("--format", "gltf,arkit,facs", "--animated", "--each-sample", "--fps", "25")


def fill(store, lexicon, library) -> None:
    """surprise-0, joy-0 and an intermediate expression (depressed) approved by lena; surprise's
    second sample rejected."""
    for word in ("surprise", "joy", "depressed"):
        store.add_result(generate(Request(word, options=Options(samples=2, seed=7)), lexicon, library), "lena")
    for target in APPROVED:
        store.record_verdict("lena", target, "approve")
    for target in REJECTED:
        store.record_verdict("lena", target, "reject")


# ------------------------------------------------------------------------------------ validator
def validate(*paths: Path) -> list[dict]:
    """The Khronos validator's report of each file (``tools/npm/validate-gltf.mjs``)."""
    node = shutil.which("node")
    assert node, "Node.js is part of the set-up (tools/setup.sh)"
    proc = subprocess.run([node, str(NPM / "validate-gltf.mjs"), *map(str, paths)], capture_output=True,
                          text=True, timeout=300)
    assert proc.stdout, proc.stderr
    return json.loads(proc.stdout)


def assert_valid(*paths: Path) -> list[dict]:
    """Every file has no error, warning, information or hint (the messages, if not)."""
    reports = validate(*paths)
    for r in reports:
        issues = r["issues"]
        bad = [m for m in issues["messages"] if m["severity"] <= 1]
        assert issues["numErrors"] == 0 and issues["numWarnings"] == 0, (r["path"], bad[:10])
        assert issues["numInfos"] == 0 and issues["numHints"] == 0, (r["path"], issues["messages"][:10])
    return reports


# ------------------------------------------------------------------------------------ read back
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
_DTYPE = {5126: np.float32, 5121: np.uint8, 5125: np.uint32}


@dataclass
class Glb:
    """A .glb read by pygltflib, with its accessors as arrays."""

    gltf: pygltflib.GLTF2
    blob: bytes

    @classmethod
    def read(cls, path: Path) -> Glb:
        g = pygltflib.GLTF2().load(str(path))
        return cls(g, g.binary_blob())

    def array(self, index: int) -> np.ndarray:
        acc = self.gltf.accessors[index]
        width, dtype = _WIDTH[acc.type], _DTYPE[acc.componentType]
        if acc.bufferView is None:
            return np.zeros((acc.count, width), dtype)
        view = self.gltf.bufferViews[acc.bufferView]
        offset = (view.byteOffset or 0) + (acc.byteOffset or 0)
        return np.frombuffer(self.blob, dtype, acc.count * width, offset).reshape(acc.count, width)

    @property
    def mesh(self) -> pygltflib.Mesh:
        return self.gltf.meshes[0]

    @property
    def target_names(self) -> list[str]:
        return list(self.mesh.extras["targetNames"])

    def positions(self, target: str | None) -> list[np.ndarray]:
        """Each primitive's vertex positions with ``target`` at weight 1 (None: the neutral face),
        as a viewer computes them: base + delta, in float64."""
        k = None if target is None else self.target_names.index(target)
        out = []
        for prim in self.mesh.primitives:
            base = self.array(prim.attributes.POSITION).astype(np.float64)
            if k is not None:
                base = base + self.array(prim.targets[k]["POSITION"]).astype(np.float64)
            out.append(base)
        return out


# ------------------------------------------------------------------------------------- three.js
class ThreeViewer:
    """``tools/npm/glb-view.html`` served on 127.0.0.1 from a folder that holds three.js (a link to
    tools/npm/node_modules) and the .glb files shown, in one headless Chromium."""

    def __init__(self, page, root: Path, port: int, lights: Mapping) -> None:
        self.page, self.root, self.port, self.lights = page, root, port, json.dumps(lights)

    def shot(self, glb: Path, target: str | None, weight: float = 1.0, size: int = 512) -> np.ndarray:
        """The RGB picture three.js draws of ``glb`` with ``target`` at ``weight``."""
        name = f"{abs(hash(str(glb)))}.glb"
        if not (self.root / name).exists():
            shutil.copy(glb, self.root / name)
        query = f"glb={name}&size={size}&weight={weight}&lights={quote(self.lights)}"
        if target is not None:
            query += f"&target={quote(target)}"
        self.page.set_viewport_size({"width": size, "height": size})
        self.page.goto(f"http://127.0.0.1:{self.port}/glb-view.html?{query}")
        self.page.wait_for_function("window.fapreview && (window.fapreview.done || window.fapreview.error)",
                                    timeout=120000)
        state = self.page.evaluate("window.fapreview")
        assert state["error"] is None, state["error"]
        url = self.page.evaluate("document.querySelector('canvas').toDataURL('image/png')")
        png = base64.b64decode(url.split(",", 1)[1])
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))

    def targets(self) -> list[str]:
        return list(self.page.evaluate("window.fapreview.targets"))


@contextmanager
def three_viewer(lights: Mapping) -> Iterator[ThreeViewer]:
    from playwright.sync_api import sync_playwright

    root = Path(tempfile.mkdtemp(prefix="fapreview-three-"))
    os.symlink(NPM / "node_modules", root / "node_modules")
    shutil.copy(NPM / "glb-view.html", root)

    class Quiet(SimpleHTTPRequestHandler):
        def log_message(self, *args) -> None:
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0), partial(Quiet, directory=str(root)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
            try:
                yield ThreeViewer(browser.new_page(), root, server.server_port, lights)
            finally:
                browser.close()
    finally:
        server.shutdown()
        server.server_close()
        thread.join()
        shutil.rmtree(root, ignore_errors=True)


# ----------------------------------------------------------------------------------------- masks
def face_mask(image: np.ndarray, background: tuple[float, float, float]) -> np.ndarray:
    """Pixels that are not the background (the head's silhouette)."""
    bg = np.round(np.asarray(background) * 255)
    return np.abs(image.astype(float) - bg).max(axis=2) > 12


def mouth_mask(image: np.ndarray, box: tuple[int, int, int, int]) -> np.ndarray:
    """In ``box`` (x0, y0, x1, y1), the pixels of the lips and of what the open mouth shows: not
    skin, by colour. Skin is a warm beige (hue 15-40 degrees, saturation 0.12 and more, bright);
    the lips and the tongue are redder, the teeth and gums grey, the cavity dark."""
    x0, y0, x1, y1 = box
    rgb = image[y0:y1, x0:x1].astype(float) / 255
    mx, mn = rgb.max(axis=2), rgb.min(axis=2)
    sat = np.where(mx > 0, (mx - mn) / np.maximum(mx, 1e-9), 0)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    hue = np.degrees(np.arctan2(np.sqrt(3) * (g - b), 2 * r - g - b)) % 360
    skin = (hue >= 15) & (hue <= 40) & (sat >= 0.12) & (mx >= 0.45)
    mask = np.zeros(image.shape[:2], bool)
    mask[y0:y1, x0:x1] = ~skin
    return mask


def iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 1.0


def project(head, point, size: int, view: str = "front") -> tuple[int, int]:
    """Pixel (col, row) of a 3-D point in fapreview's camera (``scene.camera_pose``)."""
    import math

    from fapreview.face.scene import FOV_DEGREES, camera_pose

    p = np.linalg.inv(camera_pose(head, view)) @ np.r_[point, 1.0]
    f = (size / 2) / math.tan(math.radians(FOV_DEGREES) / 2)
    return int(round(size / 2 + f * p[0] / -p[2])), int(round(size / 2 - f * p[1] / -p[2]))


def mouth_box(rig, values, size: int, margin: int = 10) -> tuple[int, int, int, int]:
    """The box round the lips (feature points 8.1-8.4, 2.2, 2.3) of the face ``values`` make, as
    fapreview deforms it, ``margin`` pixels wider on every side."""
    from fapreview.face.gltf import posed
    from fapreview.face.pose import feature_point_position

    pose, _ = posed(rig, values)
    pts = [project(rig.head, feature_point_position(rig, pose, fp), size)
           for fp in ("8.1", "8.2", "8.3", "8.4", "2.2", "2.3") if fp in rig.head.points]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return min(xs) - margin, min(ys) - margin, max(xs) + margin + 1, max(ys) + margin + 1


def opening_mask(image: np.ndarray, box: tuple[int, int, int, int]) -> np.ndarray:
    """In ``box``, what the parted lips show that is neither skin nor red: the teeth and gums
    (grey) and the mouth's dark cavity."""
    x0, y0, x1, y1 = box
    rgb = image[y0:y1, x0:x1].astype(float) / 255
    mx, mn = rgb.max(axis=2), rgb.min(axis=2)
    sat = np.where(mx > 0, (mx - mn) / np.maximum(mx, 1e-9), 0)
    mask = np.zeros(image.shape[:2], bool)
    mask[y0:y1, x0:x1] = (sat < 0.12) | (mx < 0.45)
    return mask
