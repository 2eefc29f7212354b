"""An expression as a clip: every frame of its onset-apex-offset animation rendered, and written as
an MP4, an animated GIF or a folder of PNG frames (what a researcher puts in a talk or a paper's
supplement).

The frames are :meth:`fapreview.core.animation.Timing.frames`, the same ones the animated `.fap`
export writes, so the clip shows what a player will play. Frames that hold the same values (the
apex, above all) are rendered once.
"""

from __future__ import annotations

import os
import secrets
import shutil
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..core.animation import Timing
from ..core.datafile import dumps
from ..core.errors import FapreviewError
from ..core.paths import output_problem
from .render import RenderRequest, RenderService

#: Suffixes written as one file; any other target (no suffix) is a folder of PNG frames.
FILE_FORMATS: Mapping[str, str] = {".mp4": "MP4 (H.264)", ".gif": "animated GIF"}
Progress = Callable[[int, int], None]


class ClipError(FapreviewError):
    """A clip that cannot be written where or how it was asked; the message names the target."""


@dataclass(frozen=True)
class Clip:
    """The RGB frames (each (H, W, 3) uint8) of one animation, with its timing."""

    timing: Timing
    frames: tuple[np.ndarray, ...] = field(repr=False)

    @property
    def apex(self) -> np.ndarray:
        return self.frames[self.timing.apex_frame]


def frame_requests(request: RenderRequest, timing: Timing) -> list[RenderRequest]:
    """One render request per frame: ``request`` (view, size, mode...) with each frame's values."""
    return [replace(request, values=tuple(values.items()))
            for values in timing.frames(dict(request.values))]


#: The most memory a clip's frames may take: they are held until the clip is written (and the
#: app's player holds them to play), so more would fill the memory, then the disk.
MAX_CLIP_BYTES = 2 * 2**30
#: The longest a clip may take to render, estimated from its first frames' renders.
MAX_CLIP_SECONDS = 3600.0


def _size(n: float) -> str:
    return f"{n / 2**30:.1f} GiB" if n >= 2**30 else f"{n / 2**20:.1f} MiB"


def _duration(seconds: float) -> str:
    return f"{seconds / 3600:.1f} hours" if seconds >= 3600 else (
        f"{seconds / 60:.0f} minutes" if seconds >= 60 else f"{seconds:.0f} s")


def frame_bytes(request: RenderRequest) -> int:
    """The memory one RGB frame of ``request`` takes (a pair is two faces wide)."""
    return request.size * request.size * 3 * (2 if request.mode == "pair" else 1)


def check_clip_memory(request: RenderRequest, timing: Timing) -> None:
    """Refuse, before anything renders, a clip whose frames would not fit in
    :data:`MAX_CLIP_BYTES`, saying how large it would be."""
    need = timing.n_frames * frame_bytes(request)
    if need > MAX_CLIP_BYTES:
        raise ClipError(
            f"a clip of {timing.n_frames} frames ({timing.fps} fps, {timing.onset:g} + "
            f"{timing.apex:g} + {timing.offset:g} s) at {request.size} px would hold "
            f"{_size(need)} of frames, more than the {_size(MAX_CLIP_BYTES)} fapreview holds; "
            "use a lower frame rate, shorter phases or a smaller size")


def render_clip(service: RenderService, request: RenderRequest, timing: Timing,
                progress: Progress | None = None,
                max_seconds: float = MAX_CLIP_SECONDS) -> Clip:
    """Render every frame of ``request``'s expression animated with ``timing``; identical frames
    are rendered once, all of them queued at once so the render thread never waits. A clip too
    large to hold (:func:`check_clip_memory`) is refused before anything renders, and one that
    would take more than ``max_seconds`` (estimated from the time of its second render, the
    first warms the renderer up) is refused after those two, saying how long it would take.
    ``progress(done, total)`` hears of each distinct frame rendered."""
    check_clip_memory(request, timing)
    per_frame = frame_requests(request, timing)
    unique = list(dict.fromkeys(per_frame))
    images = {}
    for req in unique[:2]:
        started = time.monotonic()
        images[req] = service.submit(req).result().image
        took = time.monotonic() - started
    if took * (len(unique) - 2) > max_seconds:
        raise ClipError(
            f"a clip of {timing.n_frames} frames needs {len(unique)} renders, about "
            f"{_duration(took * len(unique))} here at {took:.3f} s each, longer than the "
            f"{_duration(max_seconds)} fapreview renders a clip for; use a lower frame rate, "
            "shorter phases or a smaller size")
    futures = {req: service.submit(req) for req in unique[2:]}
    for done, req in enumerate(unique, 1):
        if req in futures:
            images[req] = futures[req].result().image
        if progress is not None:
            progress(done, len(unique))
    return Clip(timing, tuple(images[req] for req in per_frame))


def clip_kind(out: str | os.PathLike[str]) -> str:
    """"mp4", "gif" or "png" (a folder of frames), from the target's suffix."""
    suffix = Path(out).suffix.lower()
    if suffix in FILE_FORMATS:
        return suffix[1:]
    if suffix:
        raise ClipError(f"{out}: a clip is .mp4, .gif or a folder of PNG frames (no suffix), "
                        f"not {suffix}")
    return "png"


def write_clip(clip: Clip, out: str | os.PathLike[str]) -> Path:
    """Write ``clip`` to ``out`` (see :func:`clip_kind`) through a temporary name beside it and a
    rename, so that a failure (a full disk) never leaves half a clip under the asked name."""
    target = Path(out)
    kind = clip_kind(target)
    if kind == "png" and target.exists() and (not target.is_dir() or any(target.iterdir())):
        raise ClipError(f"{target}: a folder of PNG frames must be new or empty")
    folder = target.parent if str(target.parent) else Path(".")
    problem = output_problem(target, "folder" if kind == "png" else "file")
    if problem is not None:
        raise ClipError(f"{target} {problem}")
    if not folder.is_dir():
        raise ClipError(f"{target}: the folder {folder} does not exist")
    _check_disk(clip, kind, folder, target)
    tmp = folder / f".{target.name}.{secrets.token_hex(4)}"
    try:
        os.mkdir(tmp)  # with the umask's rights (0755 as a rule), as the export's folders
    except OSError as err:
        raise ClipError(f"{target}: cannot write the clip ({err.strerror or err})") from None
    try:
        if kind == "png":
            _write_png_frames(clip, tmp)
            if target.exists():
                target.rmdir()
            tmp.rename(target)
        else:
            part = tmp / f"clip.{kind}"
            (_write_mp4 if kind == "mp4" else _write_gif)(clip, part)
            part.replace(target)
    except OSError as err:
        raise ClipError(f"{target}: cannot write the clip ({err.strerror or err})") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return target


def distinct_runs(clip: Clip) -> int:
    """How many images a GIF of ``clip`` holds: Pillow writes a run of equal frames (the apex)
    as one image shown as long as the run lasts."""
    return 1 + sum(1 for a, b in zip(clip.frames, clip.frames[1:], strict=False) if not np.array_equal(a, b))


def _check_disk(clip: Clip, kind: str, folder: Path, target: Path) -> None:
    """Refuse a clip of PNG frames or a GIF that would not fit on the disk, from the size of its
    apex frame as a PNG times its frames (an MP4 is a small part of that)."""
    if kind == "mp4":
        return
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(clip.apex).save(buf, format="PNG", compress_level=6)
    frames = len(clip.frames) if kind == "png" else distinct_runs(clip)
    need = buf.tell() * frames
    free = shutil.disk_usage(folder).free
    if need > free:
        raise ClipError(f"{target}: the clip would take about {_size(need)} on disk, where "
                        f"{_size(free)} are free; nothing was written")


def _write_png_frames(clip: Clip, folder: Path) -> None:
    from PIL import Image

    width = max(4, len(str(len(clip.frames))))
    for i, frame in enumerate(clip.frames, 1):  # numbered from 1, as people count frames
        Image.fromarray(frame).save(folder / f"frame_{i:0{width}d}.png", compress_level=6)
    t = clip.timing
    (folder / "timing.json").write_text(dumps(
        {"fps": t.fps, "onset": t.onset, "apex": t.apex, "offset": t.offset,
         "frames": len(clip.frames), "apex_frame": t.apex_frame + 1}))


def _even(frame: np.ndarray) -> np.ndarray:
    """H.264 in yuv420p needs even sides: pad an odd one with its last row or column."""
    h, w = frame.shape[:2]
    return np.pad(frame, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge") if h % 2 or w % 2 else frame


def _write_mp4(clip: Clip, path: Path) -> None:
    import imageio.v2 as imageio

    writer = imageio.get_writer(path, format="FFMPEG", mode="I", fps=clip.timing.fps,
                                codec="libx264", quality=8, pixelformat="yuv420p",
                                macro_block_size=1, ffmpeg_log_level="error")
    try:
        for frame in clip.frames:
            writer.append_data(_even(frame))
    finally:
        writer.close()


def _write_gif(clip: Clip, path: Path) -> None:
    from PIL import Image

    images = [Image.fromarray(f) for f in clip.frames]
    # GIF delays are in hundredths of a second: 25 fps (40 ms) is exact, 30 fps comes out at 30 ms
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:], loop=0,
                   duration=round(1000 / clip.timing.fps), disposal=1, optimize=False)


def read_frames(path: str | os.PathLike[str], fps: int | None = None) -> list[np.ndarray]:
    """The RGB frames of a clip written by :func:`write_clip` (to check one, or to show it);
    ``fps`` tells a GIF's frame rate, else its shortest delay is taken as one frame."""
    target = Path(path)
    kind = clip_kind(target)
    if kind == "png":
        from PIL import Image

        return [np.asarray(Image.open(p).convert("RGB")) for p in sorted(target.glob("frame_*.png"))]
    if kind == "gif":
        from PIL import Image, ImageSequence

        with Image.open(target) as im:  # Pillow merges repeated frames: repeat them again
            parts = [(np.asarray(f.convert("RGB")), f.info.get("duration") or 0)
                     for f in ImageSequence.Iterator(im)]
        step = round(1000 / fps) if fps else min(d for _, d in parts) or 1
        return [frame for frame, d in parts for _ in range(max(1, round(d / step)))]
    import imageio.v2 as imageio

    reader = imageio.get_reader(target, format="FFMPEG")
    try:
        return [np.asarray(f)[:, :, :3] for f in reader.iter_data()]
    finally:
        reader.close()
