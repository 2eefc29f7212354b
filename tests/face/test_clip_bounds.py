"""Issue #21 (11, 12, 22) on clips: a folder of PNG frames has the umask's rights, as the export's
folders; a clip too large to hold or too long to render is refused before the hours go by,
saying how large or how long; long renders show a bar on a terminal; ``render --animated`` says
how many images its GIF holds."""

from __future__ import annotations

import os
import pty
import stat
import subprocess
import sys

import pytest

from fapreview.cli.main import main
from fapreview.core.animation import Timing
from fapreview.face.clip import ClipError, render_clip, write_clip
from fapreview.face.render import RenderRequest

pytestmark = pytest.mark.render

VALUES = {3: 700, 31: 250, 32: 250}


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def test_a_folder_of_frames_has_the_rights_of_an_export_folder(service, tmp_path):
    clip = render_clip(service, RenderRequest.of(VALUES, size=32), Timing(10, 0.1, 0.1, 0.1))
    out = write_clip(clip, tmp_path / "frames")
    mode = stat.S_IMODE(out.stat().st_mode)
    assert mode == 0o777 & ~_umask()  # main: 0700, as mkdtemp made it
    assert all(stat.S_IMODE(p.stat().st_mode) == 0o666 & ~_umask() for p in out.iterdir())


def test_a_clip_too_large_to_hold_is_refused_before_any_render(service):
    timing = Timing(1000, 60.0, 60.0, 60.0)  # within the documented bounds: 180,000 frames
    with pytest.raises(ClipError) as info:
        render_clip(service, RenderRequest.of(VALUES, size=512), timing)
    message = str(info.value)
    # 180,000 frames x 512 x 512 x 3 bytes = 131.8 GiB
    assert "a clip of 180000 frames (1000 fps, 60 + 60 + 60 s) at 512 px would hold 131.8 GiB" in message
    assert "use a lower frame rate, shorter phases or a smaller size" in message


def test_a_clip_too_long_to_render_is_refused_after_two_renders(service):
    # 5,000 frames up, 1 at the apex, 5,000 down (the same faces as up): open_jaw at 8000 x i /
    # 5000 = 1.6 i for i = 0..5000 is a different whole value at every step: 5,001 renders
    timing = Timing(1000, 5.0, 0.0, 5.0)
    seen: list[tuple[int, int]] = []
    with pytest.raises(ClipError) as info:
        render_clip(service, RenderRequest.of({3: 8000}, size=16), timing,
                    progress=lambda done, total: seen.append((done, total)), max_seconds=0.001)
    assert "a clip of 10001 frames needs 5001 renders, about" in str(info.value)
    assert "longer than the 0 s fapreview renders a clip for" in str(info.value)
    assert seen == []  # refused before the rest was queued


def test_the_bar_says_how_far_and_how_long(tmp_path):
    import io

    from fapreview.cli.progress import Bar

    stream = io.StringIO()
    bar = Bar("rendering", stream, force=True)
    bar(0, 4)
    bar(4, 4)
    bar.close()
    text = stream.getvalue()
    assert "\rrendering [" + "." * 30 + "] 0/4" in text and "] 4/4" in text
    assert text.endswith("\n")


def test_a_bar_is_drawn_only_on_a_terminal():
    import io

    from fapreview.cli.progress import Bar

    stream = io.StringIO()
    Bar("rendering", stream)(1, 2)
    assert stream.getvalue() == ""


def test_render_animated_draws_a_bar_on_a_terminal(tmp_path):
    """The command as a user runs it, in a pseudo-terminal: the bar is there (main: nothing at all
    until the clip was written)."""
    leader, follower = pty.openpty()
    done = subprocess.run([sys.executable, "-m", "fapreview", "render", "--values", "3:400",
                           "--animated", "--fps", "10", "--size", "32", "-o", "c.gif"],
                          cwd=tmp_path, stdin=follower, stdout=subprocess.PIPE, stderr=follower,
                          timeout=120)
    os.close(follower)
    said = b""
    try:
        while chunk := os.read(leader, 4096):
            said += chunk
    except OSError:  # the terminal closed with the process
        pass
    os.close(leader)
    assert done.returncode == 0
    assert b"rendering the clip's frames [" in said and b"] 6/6" in said


def test_render_animated_says_what_the_gif_holds(tmp_path, capsys):
    out = tmp_path / "c.gif"
    assert main(["render", "--values", "3:400", "--animate", "--fps", "10", "--size", "32",
                 "-o", str(out)]) == 0
    said = capsys.readouterr().out
    # 20 frames at 10 fps: 5 up, 10 held at the apex, 5 down; equal runs are one GIF image
    assert "20 frames at 10 fps, apex at frame 6 (the GIF stores 11 images: a run of equal " \
           "frames is one image, held as long)" in said
    from PIL import Image, ImageSequence

    with Image.open(out) as gif:
        assert sum(1 for _ in ImageSequence.Iterator(gif)) == 11
