"""Benchmark of the face layer (``python -m tools.bench_face``; ``make bench`` runs it too).

Prints figures measured side by side in one run, repeated and interleaved, because the machines
are shared and noisy; it is not a timed test. What it measures:

1. applying every FAP of a generated profile sample (and of all 55 FAPs the head shows) to the
   head: median milliseconds (target < 2 ms);
2. one sample from values to PNG (deform, render 512 x 512, PNG encode) against a bare pyrender
   render of the undeformed head at the same size with the same renderer: ratio (target <= 1.3);
3. a contact sheet of 3 candidates x 4 samples (+ neutral), with one render process and with a
   second (warm) process rendering every second image ahead: seconds and speed-up;
4. every frame of a 2 s clip (``face.clip.render_clip``: the animated `.fap` export's 51 frames at
   25 fps, 512 px) against the same number of bare renders (``RenderService.bare_render``):
   ratio (target <= 1.3);
5. the mesh check over every case (``fapreview mesh check``, run by the test suite too): seconds
   (target < 60 s, which tests/face/test_quality.py once asserted).
"""

from __future__ import annotations

import os
import statistics
import sys
import time
import warnings


def _median_ms(xs: list[float]) -> float:
    return statistics.median(xs) * 1000.0


def _profile_values() -> dict[int, int]:
    from fapreview.core.generate import Options, Request, generate
    from fapreview.core.lexicon import load_lexicon
    from fapreview.core.library import load_library

    result = generate(Request("depressed", options=Options(samples=4)), load_lexicon(), load_library())
    return dict(result.candidates[0].samples[0].values)


def bench_deform(repeat: int = 300) -> None:
    from fapreview.face.pose import deform
    from fapreview.face.rig import build_rig
    from fapreview.face.errors import FaceWarning
    from fapreview.face.mesh import load_head

    t0 = time.perf_counter()
    head = load_head()
    rig = build_rig(head)
    print(f"load head + build rig (once per head): {(time.perf_counter() - t0) * 1000:.0f} ms")
    profile = _profile_values()
    every = {f: 100 for f in sorted(rig.supported)}
    a, b = [], []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FaceWarning)
        for _ in range(repeat):
            t = time.perf_counter()
            deform(rig, profile, warn=False)
            a.append(time.perf_counter() - t)
            t = time.perf_counter()
            deform(rig, every, warn=False)
            b.append(time.perf_counter() - t)
    print(f"apply a profile sample ({len(profile)} FAPs, depressed): median {_median_ms(a):.2f} ms "
          f"(target < 2 ms)")
    print(f"apply all {len(every)} FAPs the head shows: median {_median_ms(b):.2f} ms")


def bench_render(repeat: int = 40) -> None:
    from fapreview.face.render import RenderRequest, RenderService

    values = _profile_values()
    with RenderService() as svc:
        print(f"back-end: {svc.backend}")
        req = RenderRequest.of(values, size=512)
        for _ in range(3):  # warm-up
            svc.render(req).png()
            svc.bare_render(512, 1)
        bare, full = [], []
        for _ in range(repeat):  # interleaved
            bare.extend(svc.bare_render(512, 1))
            t = time.perf_counter()
            svc.render(req).png()
            full.append(time.perf_counter() - t)
        mb, mf = _median_ms(bare), _median_ms(full)
        print(f"bare pyrender render of the undeformed head, 512 px: median {mb:.1f} ms")
        print(f"one sample values -> PNG (deform, render 512 px, encode): median {mf:.1f} ms")
        print(f"ratio sample/bare: {mf / mb:.2f} (target <= 1.3)")


def bench_sheet(repeat: int = 3) -> None:
    from fapreview.face.render import RenderService
    from fapreview.face.sheet import AheadWorker, SheetRow, contact_sheet
    from fapreview.core.generate import Options, Request, generate
    from fapreview.core.lexicon import load_lexicon
    from fapreview.core.library import load_library

    result = generate(Request("depressed", options=Options(samples=4)), load_lexicon(), load_library())
    rows = [SheetRow(c.id, tuple(dict(s.values) for s in c.samples)) for c in result.candidates[:3]]
    with RenderService() as svc:
        t = time.perf_counter()
        ahead = AheadWorker()
        start = time.perf_counter() - t
        try:
            contact_sheet(svc, rows, size=256)  # warm-up both
            contact_sheet(svc, rows, size=256, ahead=ahead)
            one, two = [], []
            for _ in range(repeat):
                t = time.perf_counter()
                contact_sheet(svc, rows, size=256)
                one.append(time.perf_counter() - t)
                t = time.perf_counter()
                contact_sheet(svc, rows, size=256, ahead=ahead)
                two.append(time.perf_counter() - t)
        finally:
            ahead.close()
    n = 1 + sum(len(r.samples) for r in rows)
    m1, m2 = statistics.median(one), statistics.median(two)
    print(f"contact sheet 3 x 4 (+ neutral, {n} images of 256 px): {m1:.2f} s with one render process")
    print(f"  with a second, warm process rendering ahead: {m2:.2f} s, speed-up {m1 / m2:.2f}x "
          f"on {os.cpu_count()} cores (starting that process: {start:.2f} s, once)")


def bench_clip(repeat: int = 5) -> float:
    from fapreview.core.animation import Timing
    from fapreview.face.clip import render_clip
    from fapreview.face.render import RenderRequest, RenderService

    timing = Timing()  # 25 fps, 0.5 / 1.0 / 0.5 s: 51 frames
    req = RenderRequest.of(_profile_values(), size=512)
    with RenderService() as svc:
        render_clip(svc, req, timing)  # warm-up
        svc.bare_render(512, 3)
        clips, bares = [], []
        for _ in range(repeat):  # interleaved
            t = time.perf_counter()
            render_clip(svc, req, timing)
            clips.append(time.perf_counter() - t)
            bares.append(sum(svc.bare_render(512, timing.n_frames)))
    mc, mb = statistics.median(clips), statistics.median(bares)
    print(f"all {timing.n_frames} frames of a 2 s clip (512 px, repeated frames rendered once): "
          f"median {mc:.2f} s; {timing.n_frames} bare renders: {mb:.2f} s; ratio {mc / mb:.2f} "
          "(target <= 1.3)")
    return mc / mb


def bench_mesh_check() -> float:
    from fapreview.core.lexicon import load_lexicon
    from fapreview.core.library import load_library
    from fapreview.face.checkrun import run_check
    from fapreview.face.mesh import load_head
    from fapreview.face.render import RenderService
    from fapreview.face.rig import build_rig

    rig = build_rig(load_head())
    with RenderService() as svc:
        t = time.perf_counter()
        report = run_check(rig, load_library(), load_lexicon(), svc)
        seconds = time.perf_counter() - t
    print(f"the mesh check: {report.cases} cases, {report.renders} renders in {seconds:.1f} s "
          f"(target < 60 s); {'ok' if report.ok else 'FAULTS'}")
    return seconds


def main() -> int:
    bench_deform()
    bench_render()
    bench_sheet()
    bench_clip()
    bench_mesh_check()
    return 0


if __name__ == "__main__":
    sys.exit(main())
