"""Offscreen renders of a head in a pose; with :mod:`fapreview.face.gl`, the only module that
touches pyrender and OpenGL.

Why a service with its own thread: an EGL context belongs to the thread that made it (pyrender
never releases it; a render from any other thread fails with ``EGL_BAD_ACCESS``). So one
:class:`RenderService` owns one renderer on one worker thread, from the making of its context to
its deletion when the service closes (``close()``, the ``with`` block, or the process's exit), and
everybody else (the command line, the Qt app) hands it frozen :class:`RenderRequest` objects and
gets :class:`RenderResult` images back, through a :class:`concurrent.futures.Future` or
synchronously. Back-end choice: :func:`fapreview.face.gl.choose_backend`.
"""

from __future__ import annotations

import atexit
import math
import os
import queue
import threading
import time
import warnings
import weakref
from collections.abc import Collection, Mapping
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from ..core.values import FapValues, as_dict, check_values
from .errors import FaceWarning, RenderBackendError, RenderRequestError
from .gl import choose_backend, make_offscreen, pyrender_module
from .heatmap import difference, heat_colors
from .mesh import Head, load_head
from .drawn import Drawing, draw
from .png import encode_rgb
from .pose import Pose, deform
from .scene import (AMBIENT, BACKGROUND, FOV_DEGREES, LIGHTS, MATERIALS, ZFAR, ZNEAR, Part, camera_pose,
                    eyes_part, join, mouth_parts_shown, rigid_parts, skin_part, tongue_part)
from .wrinkles import drawn_folds, fold_reach, texture, wrinkle_maps
from .rig import build_rig

Mode = Literal["expression", "pair", "heatmap", "difference"]
VIEWS: tuple[str, ...] = ("front", "three-quarter")
MODES: tuple[str, ...] = ("expression", "pair", "heatmap", "difference")
MAX_SIZE = 2048
#: OpenGL's GL_LINEAR (texture filter), named here so that no other module needs OpenGL's constants.
GL_LINEAR = 0x2601

__all__ = ["RenderRequest", "RenderResult", "RenderService", "camera_pose", "choose_backend",
           "to_png"]


# ------------------------------------------------------------------------------------ requests
@dataclass(frozen=True)
class RenderRequest:
    """One image to make. ``values`` is a sorted tuple of (FAP, value) pairs (zeros dropped), so
    that requests are hashable and equal when they ask for the same picture. ``base_values``
    (same form) are what mode ``difference`` compares ``values`` with: the face of ``values``
    coloured by how far each point of its skin is from where ``base_values`` put it."""

    values: tuple[tuple[int, int], ...] = ()
    view: str = "front"
    size: int = 512
    mode: str = "expression"
    mesh_dir: str | None = None
    heat_max_mm: float | None = None
    label: str = ""
    #: shade the folds the FAPs cause (forehead lines, the brows' furrow, nasolabial folds, the
    #: nose's wrinkle: ``wrinkles.py``); off shows the bare deformed skin
    wrinkles: bool = True
    base_values: tuple[tuple[int, int], ...] = ()

    def __post_init__(self) -> None:
        for name in ("values", "base_values"):
            vals = as_dict(getattr(self, name))
            object.__setattr__(self, name, tuple(sorted((f, v) for f, v in vals.items() if v != 0)))
        if self.base_values and self.mode != "difference":
            raise RenderRequestError(f"base values are compared only in mode 'difference', not "
                                     f"{self.mode!r}")
        if self.view not in VIEWS:
            raise RenderRequestError(f"view {self.view!r}: use one of {', '.join(VIEWS)}")
        if self.mode not in MODES:
            raise RenderRequestError(f"mode {self.mode!r}: use one of {', '.join(MODES)}")
        if not (16 <= int(self.size) <= MAX_SIZE):
            raise RenderRequestError(f"size {self.size}: use 16-{MAX_SIZE} pixels")

    @classmethod
    def of(cls, values: FapValues, **kw) -> RenderRequest:
        """A request from a ``{fap: value}`` mapping or pairs."""
        return cls(values=tuple(as_dict(values).items()), **kw)


@dataclass(frozen=True)
class RenderResult:
    """An RGB image (H, W, 3) uint8, with what the head could not show and any value warnings."""

    request: RenderRequest
    image: np.ndarray = field(repr=False)
    unsupported: Mapping[int, str]
    warnings: tuple[str, ...]
    seconds: float
    #: the FAP values the face was drawn with: as asked, except those the head cannot show as
    #: asked (each named in ``warnings``), for a table that marks them
    drawn: Mapping[int, int] = field(default_factory=dict)
    #: per FAP asked (and per FAP drawn though not asked) its asked and drawn value and why each
    #: reduction (:class:`fapreview.face.drawn.Drawing`); None only for results made by hand
    drawing: Drawing | None = None

    def png(self, compress_level: int = 1) -> bytes:
        return to_png(self.image, compress_level)

    def save(self, path: str | os.PathLike) -> None:
        with open(path, "wb") as fh:
            fh.write(self.png(6))


def to_png(image: np.ndarray, compress_level: int = 1) -> bytes:
    """PNG bytes of an RGB array (a fast compression level by default: PNG size matters less
    than time in a review loop; ``png.py`` says why not Pillow's encoder)."""
    return encode_rgb(image, compress_level)


# --------------------------------------------------------------------------------------- scene
def _light_pose(direction: ArrayLike) -> np.ndarray:
    """A directional light shining along ``direction`` (pyrender lights shine along their -z)."""
    z = -np.asarray(direction, float)
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2] = x, np.cross(z, x), z
    return pose


@dataclass(frozen=True)
class _BareRender:
    size: int
    repeat: int


class _Scene:
    """One head's pyrender scene, owned by the render thread: skin and eyes are re-made per frame
    (new vertex buffers), the teeth (if the head has them) are fixed meshes moved by their node
    poses, camera and lights are fixed. What is drawn comes from :mod:`.scene`, which the glTF
    export reads too."""

    def __init__(self, pyrender, head: Head) -> None:
        from PIL import Image

        self.pr = pyrender
        self.head = head
        self.rig = build_rig(head)
        self.scene = pyrender.Scene(bg_color=[*BACKGROUND, 1.0], ambient_light=list(AMBIENT))
        self.skin_material = self._material("skin")
        if head.eye_texture is not None:
            tex = pyrender.Texture(source=np.asarray(Image.open(head.eye_texture).convert("RGB")),
                                   source_channels="RGB")
            self.eye_material = self._material("eyes", baseColorTexture=tex)
        else:
            self.eye_material = self._material("eyes_plain")
        for color, intensity, direction in LIGHTS:
            self.scene.add(pyrender.DirectionalLight(color=list(color), intensity=intensity),
                           pose=_light_pose(direction))
        self.camera = pyrender.PerspectiveCamera(yfov=math.radians(FOV_DEGREES), znear=ZNEAR, zfar=ZFAR)
        self.camera_node = self.scene.add(self.camera, pose=camera_pose(head, "front"))
        self.nodes: list = []
        # the teeth and gums (one node per arch) are made again each frame: their light comes
        # through the lips' opening (``mouthlight.py``, in ``scene.rigid_parts``)
        self.teeth_nodes: dict = {}
        self.neutral = deform(self.rig, {}, warn=False)
        # which triangles of the skin and of the tongue (appended to it when shown) each fold
        # reaches, made once: their uv are the head's, whatever the pose
        self.reach: dict[str, tuple[int, dict[str, np.ndarray]]] = {}

    def _material(self, name: str, **extra):
        m = MATERIALS[name]
        return self.pr.MetallicRoughnessMaterial(baseColorFactor=list(m.base_color), metallicFactor=0.0,
                                                 roughnessFactor=m.roughness, **extra)

    def _teeth(self, pose: Pose, show: bool, lit: bool = False) -> None:
        """Each arch and its gums as a node, where the pose put them and as bright as the lips'
        opening lets them be (``lit``: fully, for the benchmark's static scene)."""
        for node in self.teeth_nodes.values():
            self.scene.remove_node(node)
        self.teeth_nodes = {}
        if not show:
            return
        by_arch: dict[str, list] = {}
        for part in rigid_parts(self.head, pose, lit=lit):
            arch = part.name.split("_", 1)[1]
            if arch in pose.teeth:
                by_arch.setdefault(arch, []).append(self._primitive(part, self._material(part.material), False))
        for arch, prims in by_arch.items():
            self.teeth_nodes[arch] = self.scene.add(self.pr.Mesh(prims))

    def set_pose(self, pose: Pose, colors: np.ndarray | None = None, shading: np.ndarray | None = None,
                 folds: Collection[str] = ()) -> None:
        """Put a pose in the scene; ``shading`` is the wrinkles' texture (``wrinkles.texture``) of
        ``folds``. The skin, the brow strips and (with the lips parted) the tongue are one
        primitive, or two with a shading: the triangles the folds reach textured, the rest not
        (the same picture, ~6 ms sooner on llvmpipe). The two eyeballs are another: every
        primitive made per frame costs a buffer upload."""
        pr = self.pr
        for node in self.nodes:
            self.scene.remove_node(node)
        self.nodes = []
        head = self.head
        material = self.skin_material
        if shading is not None:
            material = self._material("skin", baseColorTexture=pr.Texture(
                source=shading, source_channels="RGB",
                sampler=pr.Sampler(magFilter=GL_LINEAR, minFilter=GL_LINEAR)))  # no mipmaps: cheaper on llvmpipe
        show = mouth_parts_shown(pose)
        soft = [skin_part(head, pose, colors)]
        tongue = tongue_part(head, pose) if show else None
        if tongue is not None:
            soft.append(tongue)
        skin = join("skin", soft)
        if shading is None:
            prims = [self._primitive(skin, material, with_uv=False)]
        else:
            reached = np.concatenate([self._reached(p, folds) for p in soft])
            prims = [self._primitive(skin, m, with_uv=uv, faces=skin.faces[keep])
                     for m, uv, keep in ((self.skin_material, False, ~reached), (material, True, reached))
                     if keep.any()]
        self.nodes.append(self.scene.add(pr.Mesh(prims)))
        eyes = eyes_part(head, pose)
        if eyes is not None:
            self.nodes.append(self.scene.add(pr.Mesh([self._primitive(eyes, self.eye_material, with_uv=True)])))
        self._teeth(pose, show)

    def _reached(self, part: Part, folds: Collection[str]) -> np.ndarray:
        """(m,) bool over the part's triangles: those one of ``folds`` can darken."""
        if part.name not in self.reach:
            assert part.uv is not None
            self.reach[part.name] = (len(part.faces), fold_reach(wrinkle_maps(self.head), part.uv, part.faces))
        count, by_fold = self.reach[part.name]
        hit = np.zeros(count, bool)
        for fold in folds:
            hit |= by_fold[fold]
        return hit

    def _primitive(self, part: Part, material, with_uv: bool, faces: np.ndarray | None = None):
        """``part`` as a pyrender primitive (only ``faces`` of its triangles when given)."""
        uv = part.uv.astype(np.float32) if with_uv and part.uv is not None else None
        return self.pr.Primitive(positions=part.positions.astype(np.float32),
                                 normals=part.normals.astype(np.float32), color_0=part.colors,
                                 texcoord_0=uv, indices=(part.faces if faces is None else faces).astype(np.int32),
                                 material=material)

    def set_view(self, view: str) -> None:
        self.scene.set_pose(self.camera_node, camera_pose(self.head, view))


# -------------------------------------------------------------------------------------- service
class RenderService:
    """One OpenGL renderer on its own thread; submit requests from any thread.

    >>> with RenderService() as svc:                                     # doctest: +SKIP
    ...     png = svc.render(RenderRequest.of({3: 400, 31: 200})).png()
    """

    def __init__(self, mesh_dir: str | os.PathLike | None = None) -> None:
        self.default_mesh = None if mesh_dir is None else str(mesh_dir)
        self.backend = choose_backend()
        load_head(self.default_mesh)  # fail early, on the caller's thread, for a broken asset
        self._queue: queue.Queue = queue.Queue()
        self._closed = False
        self._closing = threading.Lock()  # no request slips in behind the closing marker
        self._ready: Future = Future()
        self._thread = threading.Thread(target=self._run, name="fapreview-render", daemon=True)
        self._thread.start()
        self._ready.result()  # re-raises a failure to make the GL context
        _live.add(self)

    # -- public
    def submit(self, request: RenderRequest) -> Future:
        """Queue a request; the future gives a :class:`RenderResult` (or the error)."""
        fut: Future = Future()
        with self._closing:
            if self._closed:
                raise RuntimeError("the render service is closed")
            self._queue.put((request, fut))
        return fut

    def render(self, request: RenderRequest) -> RenderResult:
        """Render synchronously (from any thread but the service's own)."""
        return self.submit(request).result()

    def unsupported(self, mesh_dir: str | os.PathLike | None = None) -> Mapping[int, str]:
        """FAP -> why this head cannot show it (tongue, pupils, ears...), for callers that must
        say so wherever a profile uses one (the same cached rig the renders use)."""
        head = load_head(self.default_mesh if mesh_dir is None else str(mesh_dir))
        return dict(build_rig(head).unsupported)

    def close(self) -> None:
        """Render what is queued, then delete the renderer and its GL context on the render
        thread and wait for it: nothing of the service is left for a finaliser."""
        with self._closing:
            if self._closed:
                return
            self._closed = True
            self._queue.put(None)
        if threading.current_thread() is not self._thread:
            self._thread.join()
        _live.discard(self)

    def __enter__(self) -> RenderService:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- the render thread
    def _run(self) -> None:
        try:
            pr = pyrender_module()
            renderer = make_offscreen(512)
        except Exception as err:  # handed to the caller's thread
            self._ready.set_exception(err if isinstance(err, RenderBackendError) else RenderBackendError(
                f"cannot make an OpenGL context with {self.backend} ({err})"))
            return
        self._ready.set_result(True)
        scenes: dict[str, _Scene] = {}
        try:
            while True:
                item = self._queue.get()
                if item is None:
                    break
                self._serve(pr, renderer, scenes, *item)
                del item
        finally:
            scenes.clear()
            renderer.delete()

    def _serve(self, pr, renderer, scenes: dict, request, fut: Future) -> None:
        if not fut.set_running_or_notify_cancel():
            return
        try:
            if isinstance(request, _BareRender):
                fut.set_result(self._bare(pr, renderer, scenes, request))
            else:
                fut.set_result(self._render_one(pr, renderer, scenes, request))
        except BaseException as err:  # the caller gets it
            fut.set_exception(err)

    def _scene(self, pr, scenes: dict, mesh_dir: str | None) -> _Scene:
        head = load_head(mesh_dir if mesh_dir is not None else self.default_mesh)
        key = str(head.path)
        if key not in scenes:
            scenes[key] = _Scene(pr, head)
        return scenes[key]

    def _bare(self, pr, renderer, scenes: dict, req: _BareRender) -> list[float]:
        sc = self._scene(pr, scenes, None)
        renderer.viewport_width = renderer.viewport_height = req.size
        sc.set_view("front")
        sc.set_pose(sc.neutral)
        sc._teeth(sc.neutral, True, lit=True)  # the same static scene as a sample: teeth drawn
        out = []
        for _ in range(req.repeat):
            t = time.perf_counter()
            renderer.render(sc.scene)
            out.append(time.perf_counter() - t)
        return out

    def _render_one(self, pr, renderer, scenes: dict, req: RenderRequest) -> RenderResult:
        t0 = time.perf_counter()
        sc = self._scene(pr, scenes, req.mesh_dir)
        values = dict(req.values)
        unsupported = {f: r for f, r in sc.rig.unsupported.items() if values.get(f)}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FaceWarning)
            pose, drawing = draw(sc.rig, values)
        problems = tuple(check_values(values)) + drawing.warnings()
        size = int(req.size)
        if renderer.viewport_width != size or renderer.viewport_height != size:
            renderer.viewport_width = renderer.viewport_height = size
        sc.set_view(req.view)

        def paint(p: Pose, colors=None, shading=None) -> np.ndarray:
            sc.set_pose(p, colors, shading, folds)
            color, _ = renderer.render(sc.scene)
            return np.ascontiguousarray(color[:, :, :3])

        # the wrinkles shade the expression's own skin: a heat map colours it instead
        shaded = req.wrinkles and req.mode in ("expression", "pair")
        folds = drawn_folds(drawing.values) if shaded else {}
        shading = texture(wrinkle_maps(sc.head), folds)
        if req.mode == "expression":
            image = paint(pose, shading=shading)
        elif req.mode == "pair":
            image = np.concatenate([paint(sc.neutral), paint(pose, shading=shading)], axis=1)
        else:
            moved = pose.local_displacement
            if req.mode == "difference":  # where the two poses differ, on the face of ``values``
                base, base_drawing = draw(sc.rig, dict(req.base_values))
                moved = difference(pose.skin, base.skin)
                problems += tuple(f"base: {n}" for n in base_drawing.warnings())
            colors, vmax = heat_colors(moved, req.heat_max_mm)
            image = paint(pose, colors)
            from .heatmap import add_scale_bar

            image = add_scale_bar(image, vmax)
        return RenderResult(request=req, image=image, unsupported=unsupported, warnings=problems,
                            seconds=time.perf_counter() - t0, drawn=drawing.values, drawing=drawing)

    def bare_render(self, size: int = 512, repeat: int = 1) -> list[float]:
        """Seconds per plain render of the undeformed head's already-built scene, on the render
        thread with the same renderer: the yardstick of ``tools/bench_face.py``."""
        fut: Future = Future()
        self._queue.put((_BareRender(size, repeat), fut))
        return fut.result()


#: Services not closed yet: the process's exit closes them, so that their GL contexts are deleted
#: by their own threads rather than abandoned mid-use.
_live: weakref.WeakSet[RenderService] = weakref.WeakSet()


@atexit.register
def _close_live_services() -> None:
    for service in list(_live):
        service.close()
