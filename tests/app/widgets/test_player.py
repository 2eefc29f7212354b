"""The player in the review window, with the real renderer: P plays the sample as the animated
`.fap` export's frames, rendered in the background and shown once ready; the bar and the model
agree both ways; its first frame is the neutral render and its apex the still render, pixel for
pixel; Space still holds neutral; Save clip writes the same frames."""

from __future__ import annotations

import numpy as np
from PIL import Image
from PySide6.QtCore import Qt

from fapreview.app.model.ports import RenderKey
from fapreview.core.animation import Timing

from test_review_flow import generate_word, key, wait_render


def pixels(image) -> np.ndarray:
    """An RGB888 QImage as an (H, W, 3) array."""
    h, w = image.height(), image.width()
    raw = np.frombuffer(image.constBits(), np.uint8, count=image.bytesPerLine() * h)
    return raw.reshape(h, image.bytesPerLine())[:, :3 * w].reshape(h, w, 3).copy()


def direct(qtbot, render, key: RenderKey) -> np.ndarray:
    """A render of ``key`` straight from the render port, outside the queue and its cache."""
    future = render.submit(RenderKey(key.values, key.view, key.size, key.mode, None))
    qtbot.waitUntil(future.done, timeout=30000)
    return pixels(future.result().image)


def test_p_plays_the_export_frames_once_rendered(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="pia")
    generate_word(qtbot, window, "sad", samples=1)
    wait_render(qtbot, window)
    c, playback = window.controller, window.playback
    player = playback.player
    assert player.n_frames == Timing().n_frames == 51 and not player.active
    key(qtbot, window, Qt.Key.Key_P)
    assert player.playing and player.active
    assert "frames ready" in playback.bar.frame_text.text()  # what it has, and says so
    qtbot.waitUntil(lambda: player.all_ready, timeout=60000)
    qtbot.waitUntil(lambda: "ready" not in playback.bar.frame_text.text(), timeout=2000)
    start = player.position
    qtbot.wait(400)
    assert player.position != start  # the Qt timer moves it (looping)
    key(qtbot, window, Qt.Key.Key_P)
    assert not player.playing and playback.bar.play_button.text() == "Play (P)"

    # widget -> model -> widget
    playback.bar.scrubber.setValue(30)
    assert player.position == 30 and window.face.wanted == player.frames[30]
    assert playback.bar.frame_text.text().startswith("frame 31/51 · 1.20 s")
    playback.bar.loop.setChecked(False)
    assert not player.loop
    player.seek(3)
    playback.bar.show_player(player)
    assert playback.bar.scrubber.value() == 3

    # the first frame is the neutral render, the apex the still render of the same values
    first = pixels(window.queue.cached(player.frames[0]).image)
    assert player.frames[0] == c.display.neutral_key()
    assert np.array_equal(first, direct(qtbot, render, c.display.neutral_key()))
    still = c.plan.key_for(c.current_target, heatmap=False)
    apex = pixels(window.queue.cached(player.frames[Timing().apex_frame]).image)
    assert np.array_equal(apex, direct(qtbot, render, still))
    middle = pixels(window.queue.cached(player.frames[6]).image)
    assert not np.array_equal(middle, first) and not np.array_equal(middle, apex)

    # Space still holds neutral
    qtbot.keyPress(window.face, Qt.Key.Key_Space)
    assert window.face.wanted == c.display.neutral_key()
    qtbot.keyRelease(window.face, Qt.Key.Key_Space)
    assert window.face.wanted == player.frames[3]

    # the next sample: stopped, the still on screen again
    key(qtbot, window, Qt.Key.Key_Down)
    assert not player.active and window.face.wanted == c.plan.key_for(c.current_target)


def test_timing_options_and_save_clip(qtbot, make_window, store, render, tmp_path):
    window = make_window(store, render, reviewer="quin")
    generate_word(qtbot, window, "sad", samples=1)
    wait_render(qtbot, window)
    bar, player = window.playback.bar, window.playback.player
    bar.fps.setValue(10)
    bar.phases["onset"].setValue(0.3)
    bar.phases["apex"].setValue(0.2)
    bar.phases["offset"].setValue(0.3)
    assert player.timing == Timing(10, 0.3, 0.2, 0.3) and player.n_frames == 8
    assert bar.scrubber.maximum() == 7
    out = tmp_path / "frames"
    heard: list[tuple[int, int]] = []
    window.playback.clipProgress.connect(lambda done, total: heard.append((done, total)))
    with qtbot.waitSignal(window.playback.clipSaved, timeout=60000) as saved:
        window.playback.save_clip(str(out))
    assert saved.args == [str(out)]
    # the bar (issue #21, 12): busy first, then each of the 4 distinct renders (3 up, the apex;
    # the 3 down are the same faces), and hidden once written
    assert heard == [(0, 0), (1, 4), (2, 4), (3, 4), (4, 4)]
    assert bar.clip_progress.isHidden()
    files = sorted(out.glob("frame_*.png"))
    assert len(files) == 8 and (out / "timing.json").is_file()
    key(qtbot, window, Qt.Key.Key_P)
    qtbot.waitUntil(lambda: player.all_ready, timeout=60000)
    apex = np.asarray(Image.open(files[3]).convert("RGB"))
    shown = pixels(window.queue.cached(player.frames[3]).image)
    assert np.array_equal(apex, shown)  # the clip's apex is the player's apex
    bad = tmp_path / "clip.avi"
    window.playback.save_clip(str(bad))
    qtbot.waitUntil(lambda: bool(window.errors.messages), timeout=10000)
    assert "a clip is .mp4, .gif or a folder" in window.errors.messages[-1]
    assert not bad.exists()
    bar.fps.setValue(120)  # the most the bar offers: 3,600 frames of 10 + 10 + 10 s
    for box in bar.phases.values():
        box.setValue(10.0)
    said = len(window.errors.messages)
    window.playback.save_clip(str(tmp_path / "huge.mp4"))
    qtbot.waitUntil(lambda: len(window.errors.messages) > said, timeout=10000)
    assert "a clip of 3600 frames (120 fps, 10 + 10 + 10 s)" in window.errors.messages[-1]
    assert "GiB of frames" in window.errors.messages[-1] and not (tmp_path / "huge.mp4").exists()
