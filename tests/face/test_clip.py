"""Clips of an expression, rendered for real and read back: the first frame is the neutral face,
the apex frame is the still render of the same values, and MP4, GIF and PNG frames hold them."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fapreview.core.animation import Timing
from fapreview.face.clip import ClipError, read_frames, render_clip, write_clip
from fapreview.face.render import RenderRequest

pytestmark = pytest.mark.render

VALUES = {3: 700, 31: 250, 32: 250, 53: 150, 54: 150}
TIMING = Timing(fps=10, onset=0.3, apex=0.2, offset=0.3)  # 3 up, 2 held, 3 down
SIZE = 96


@pytest.fixture(scope="module")
def clip(service):
    return render_clip(service, RenderRequest.of(VALUES, size=SIZE), TIMING)


def test_first_and_last_frames_are_neutral_and_the_apex_is_the_still(service, clip):
    neutral = service.render(RenderRequest(size=SIZE)).image
    still = service.render(RenderRequest.of(VALUES, size=SIZE)).image
    assert len(clip.frames) == TIMING.n_frames == 8
    assert np.array_equal(clip.frames[0], neutral)
    assert np.array_equal(clip.frames[-1], neutral)
    assert np.array_equal(clip.apex, still) and np.array_equal(clip.frames[4], still)
    assert not np.array_equal(still, neutral)


def test_the_onset_moves_steadily_towards_the_apex(clip):
    far = [np.abs(f.astype(int) - clip.apex.astype(int)).sum() for f in clip.frames[:4]]
    assert far[0] > far[1] > far[2] > far[3] == 0


def test_png_frames_hold_every_frame_exactly_with_the_timing(clip, tmp_path):
    out = write_clip(clip, tmp_path / "frames")
    names = sorted(p.name for p in out.iterdir())
    assert names[0] == "frame_0001.png" and names[-2] == "frame_0008.png"
    assert all(np.array_equal(a, b) for a, b in zip(read_frames(out), clip.frames, strict=True))
    assert json.loads((out / "timing.json").read_text())["apex_frame"] == 4


def test_an_mp4_decodes_to_the_same_frames_nearly(clip, tmp_path):
    out = write_clip(clip, tmp_path / "clip.mp4")
    frames = read_frames(out)
    assert len(frames) == len(clip.frames)
    for got, want in zip(frames, clip.frames, strict=True):
        assert got.shape == want.shape
        assert np.abs(got.astype(int) - want.astype(int)).mean() < 4  # lossy, but the same face
    assert [p.name for p in tmp_path.iterdir()] == ["clip.mp4"]  # no temporary left behind


def test_a_gif_holds_every_frame_at_the_frame_rate(clip, tmp_path):
    from PIL import Image

    out = write_clip(clip, tmp_path / "clip.gif")
    with Image.open(out) as im:  # repeated frames merge into one of a longer delay
        durations = []
        for i in range(getattr(im, "n_frames", 1)):
            im.seek(i)
            durations.append(im.info["duration"])
    assert durations[0] == 100 and sum(durations) == 100 * len(clip.frames)
    frames = read_frames(out, fps=TIMING.fps)
    assert len(frames) == len(clip.frames) == len(read_frames(out))
    apex = frames[TIMING.apex_frame]
    assert np.abs(apex.astype(int) - clip.apex.astype(int)).mean() < 6  # 256-colour palette


@pytest.mark.parametrize("name", ["clip.avi", "full"])
def test_bad_targets_are_refused_with_the_target_named(clip, tmp_path, name):
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("")
    with pytest.raises(ClipError, match=name):
        write_clip(clip, tmp_path / name)
