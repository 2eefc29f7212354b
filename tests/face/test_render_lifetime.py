"""The render service owns its GL objects from making to deletion: a closed service, or the garbage
it leaves, never breaks another one, wherever and whenever the garbage collector runs."""

from __future__ import annotations

import gc
import os
import subprocess
import sys

import numpy as np
import pytest

from fapreview.face import render
from fapreview.face.errors import MeshError
from fapreview.face.render import RenderRequest, RenderService

pytestmark = pytest.mark.render

REQ = RenderRequest.of({3: 600, 31: 200, 32: 200}, size=64)


def _used_and_failed(tmp_path) -> None:
    """A service that rendered once and answered one request with an error, then closed: the
    error's traceback keeps the render thread's frame in a reference cycle, which only the
    garbage collector frees (what the command line's tests leave behind)."""
    svc = RenderService()
    svc.render(REQ)
    with pytest.raises(MeshError):  # no head in an empty folder
        svc.render(RenderRequest(mesh_dir=str(tmp_path)))
    svc.close()


def test_garbage_collected_on_a_live_render_thread_breaks_nothing(monkeypatch, tmp_path):
    live = RenderService()
    try:
        reference = live.render(REQ).image
        gc.disable()  # the leftovers wait for the collection below, on the live render thread
        _used_and_failed(tmp_path)
        real = render.deform

        def deform_then_collect(*args, **kwargs):
            gc.collect()
            return real(*args, **kwargs)

        monkeypatch.setattr(render, "deform", deform_then_collect)
        for _ in range(3):
            assert np.array_equal(live.render(REQ).image, reference)
    finally:
        gc.enable()
        live.close()


def test_hundreds_of_services_opened_and_closed_keep_every_service_rendering(
        service, monkeypatch, tmp_path):
    reference = service.render(REQ).image
    real = render.deform

    def deform_then_collect(*args, **kwargs):  # every render collects, on its own render thread
        gc.collect()
        return real(*args, **kwargs)

    monkeypatch.setattr(render, "deform", deform_then_collect)
    gc.disable()
    try:
        for i in range(300):
            if i % 30 == 0:
                _used_and_failed(tmp_path)
            with RenderService() as svc:
                if i % 60 == 0:
                    assert np.array_equal(svc.render(REQ).image, reference), i
            if i % 20 == 0:
                assert np.array_equal(service.render(REQ).image, reference), i
        with RenderService() as svc:
            assert np.array_equal(svc.render(REQ).image, reference)
        assert np.array_equal(service.render(REQ).image, reference)
    finally:
        gc.enable()


def test_a_closed_service_refuses_work_and_closes_once():
    svc = RenderService()
    svc.close()
    svc.close()
    with pytest.raises(RuntimeError, match="closed"):
        svc.submit(REQ)


def test_services_left_open_are_closed_at_exit_without_noise():
    code = ("from fapreview.face.render import RenderService, RenderRequest\n"
            "a, b = RenderService(), RenderService()\n"
            "req = RenderRequest.of({3: 500}, size=32)\n"
            "a.render(req); b.render(req)\n"
            "print('rendered')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout == "rendered\n"
    assert out.stderr == ""


def test_unusable_egl_falls_back_to_osmesa_and_says_so_once():
    """A machine whose EGL finds no driver (here: libglvnd pointed at no vendor file)."""
    env = {k: v for k, v in os.environ.items() if k not in ("FAPREVIEW_GL", "PYOPENGL_PLATFORM")}
    env["__EGL_VENDOR_LIBRARY_FILENAMES"] = "/nonexistent/egl_vendor.json"
    code = ("from fapreview.face.render import RenderService, RenderRequest, choose_backend\n"
            "for size in (32, 48):\n"
            "    with RenderService() as s:\n"
            "        image = s.render(RenderRequest(size=size)).image\n"
            "print(choose_backend(), image.shape[0], image.std() > 10)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["osmesa", "48", "True"]
    assert out.stderr.count("rendering with OSMesa instead") == 1
