"""An expression as a clip: every frame of its onset-apex-offset animation rendered, and written as
an MP4, an animated GIF or a folder of PNG frames (what a researcher puts in a talk or a paper's
supplement).

The frames are :meth:`fapreview.core.animation.Timing.frames`, the same ones the animated `.fap`
export writes, so the clip shows what a player will play. Frames that hold the same values (the
apex, above all) are rendered once.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..core.animation import Timing
from ..core.datafile import dumps
from ..core.errors import FapreviewError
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


def render_clip(service: RenderService, request: RenderRequest, timing: Timing,
                progress: Progress | None = None) -> Clip:
    """Render every frame of ``request``'s expression animated with ``timing``; identical frames
    are rendered once, all of them queued at once so the render thread never waits."""
    per_frame = frame_requests(request, timing)
    unique = list(dict.fromkeys(per_frame))
    futures = {req: service.submit(req) for req in unique}
    images = {}
    for done, req in enumerate(unique, 1):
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
    if not folder.is_dir():
        raise ClipError(f"{target}: the folder {folder} does not exist")
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=folder))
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
