"""``render --as-player xface``: the face drawn as Xface shows the values (its lip partner rule
applied), checked by the pixels of the outer lip that Xface moves and fapreview does not."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fapreview.cli.main import main


@pytest.mark.render
def test_render_as_xface_shows_the_filled_partner(tmp_path: Path, capsys) -> None:
    # raise_b_midlip alone: Xface copies it onto raise_b_midlip_o (52), which moves the outer lip
    args = ["render", "--values", "5:-400", "--size", "128"]
    assert main([*args, "-o", str(tmp_path / "plain.png")]) == 0
    assert "FAP 52" not in capsys.readouterr().err
    assert main([*args, "--as-player", "xface", "-o", str(tmp_path / "xface.png")]) == 0
    assert "as Xface shows it: FAP 52 (raise_b_midlip_o) = -400, from FAP 5" in \
        capsys.readouterr().err
    assert main(["render", "--values", "5:-400,52:-400", "--size", "128", "-o",
                 str(tmp_path / "both.png")]) == 0
    images = {n: np.asarray(Image.open(tmp_path / f"{n}.png"), dtype=int)
              for n in ("plain", "xface", "both")}
    assert np.array_equal(images["xface"], images["both"])  # what Xface applies, drawn
    assert np.abs(images["xface"] - images["plain"]).max() > 40  # the outer lip moved
