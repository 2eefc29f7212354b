"""The player's state without Qt: its frames are the animated `.fap` export's frames (one code path,
core.animation.Timing), repeated frames share one render key, frames become ready one by one,
and playback follows the clock, loops or stops."""

from __future__ import annotations

import pytest

from fapreview.app.model.player import Player, frame_keys
from fapreview.app.model.ports import RenderKey
from fapreview.core.animation import Timing
from fapreview.core.errors import FapreviewError
from fapreview.core.review_terms import Target

VALUES = {3: 300, 19: -120, 31: 80}


def loaded(timing: Timing | None = None) -> tuple[Player, RenderKey]:
    p = Player(timing)
    still = RenderKey.of(VALUES, "front", 512, "plain", Target(7, 0))
    p.load(VALUES, "front", 512, still)
    return p, still


def test_frames_are_the_export_frames_with_shared_keys():
    t = Timing()
    keys = frame_keys(VALUES, t, "front", 512, None)
    assert len(keys) == t.n_frames == 51
    for key, values in zip(keys, t.frames(VALUES), strict=True):
        assert dict(key.values) == {f: v for f, v in values.items() if v != 0}
    p, still = loaded()
    assert p.frames[0] == RenderKey.neutral("front", 512)  # the neutral face, as Space shows it
    apex = range(t.apex_frame, t.apex_frame + t.phase_frames[1])
    assert all(p.frames[i] == still for i in apex)  # the still's key: rendered (and cached) once
    distinct = p.render_keys()
    assert len(distinct) == len(set(p.frames)) < 20  # 51 frames, few renders
    assert distinct[0] == p.frames[0] and distinct[1] == still


def test_frames_ready_one_by_one_and_the_bar_says_so():
    p, still = loaded()
    assert p.shown_key() is None and "0/51 frames ready" in p.view().text
    p.seek(30)
    assert p.mark_ready(still) and not p.mark_ready(RenderKey.neutral("front", 64))
    assert p.ready == Timing().phase_frames[1] and not p.all_ready
    assert p.shown_key() == still
    assert p.view().text == f"frame 31/51 · 1.20 s of 2.04 s · 25 fps · {p.ready}/51 frames ready"
    p.seek(5)  # onset frames not rendered: the nearest rendered one is after it
    assert p.shown_key() == still
    p.mark_ready(p.frames[0])
    assert p.shown_key() == p.frames[0]  # now the nearest before it
    for key in p.render_keys():
        p.mark_ready(key)
    assert p.all_ready and "ready" not in p.view().text and p.render_keys() == []
    p.forget_ready()
    assert p.ready == 0


def test_playback_follows_the_clock_loops_and_stops():
    p, _ = loaded()
    assert not p.active
    p.play(10.0)
    assert p.active and p.playing
    assert p.tick(10.0) == 0
    assert p.tick(10.0 + 0.039) == 0 and p.next_due() == pytest.approx(10.04)
    assert p.tick(10.0 + 0.041) == 1
    assert p.tick(10.0 + 1.0) == 25  # a late tick skips frames, never stretches the clip
    assert p.next_due() == pytest.approx(10.0 + 26 / 25)
    assert p.tick(10.0 + 2.04 + 0.1) == 2  # looped
    p.pause()
    assert p.tick(50.0) == 2 and p.next_due() is None
    p.set_loop(False)
    p.play(20.0)  # from where it was
    assert p.tick(20.0 + 0.04) == 3
    assert p.tick(99.0) == 50 and not p.playing  # stopped on the last frame
    p.play(100.0)  # at the end without loop: again from the start
    assert p.position == 0
    p.seek(40, now=101.0)
    assert p.tick(101.0 + 0.04) == 41
    p.toggle(102.0)
    assert not p.playing


def test_timing_is_an_option_and_the_core_checks_it():
    p, still = loaded()
    p.seek(20)
    p.set_timing(Timing(fps=10, onset=0.2, apex=0.3, offset=0.2))
    assert p.n_frames == 7 and p.position == 0 and p.frames[2] == still
    with pytest.raises(FapreviewError, match="fps"):
        Timing(fps=0)
    p.load(VALUES, "front", 512, still)  # the same source again: nothing is reset
    p.seek(3)
    p.load(VALUES, "front", 512, still)
    assert p.position == 3
    p.load(VALUES, "three-quarter", 512, None)
    assert p.position == 0 and p.frames[0].view == "three-quarter"
