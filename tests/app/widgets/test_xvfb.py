"""The real window on a real X server (Xvfb): it starts, shows a render, and saves a screenshot that
is not blank. Like ``python -m fapreview.app`` on a desktop, with the xcb platform plugin."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

pytestmark = [pytest.mark.xvfb, pytest.mark.render]


def test_real_window_shows_a_render_and_saves_a_screenshot(tmp_path: Path) -> None:
    assert shutil.which("xvfb-run"), "xvfb-run is missing: tools/setup.sh installs Debian's xvfb"
    shot = tmp_path / "window.png"
    db = tmp_path / "review.sqlite3"
    env = {k: v for k, v in os.environ.items() if not k.startswith("QT_")}
    env["QT_QPA_PLATFORM"] = "xcb"
    env.pop("DISPLAY", None)
    proc = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", sys.executable, "-m", "fapreview.app",
         "--screenshot", str(shot), "--db", str(db), "--timeout", "60"],
        env=env, capture_output=True, text=True, timeout=120,
        cwd=Path(__file__).resolve().parents[3])
    assert proc.returncode == 0, proc.stderr
    assert "first render on screen" in proc.stdout
    image = np.asarray(Image.open(shot).convert("RGB")).astype(float)
    h, w, _ = image.shape
    assert w >= 800 and h >= 600
    assert image.std() > 20  # not blank
    # The face view is the centre of the window: the head's skin is there (reddish, bright),
    # not the dark placeholder.
    centre = image[h // 3: 2 * h // 3, 2 * w // 5: 3 * w // 5]
    r, g, b = centre[..., 0].mean(), centre[..., 1].mean(), centre[..., 2].mean()
    assert r > 120 and r > b, (r, g, b)
    assert db.is_file()  # the database given, never db/
