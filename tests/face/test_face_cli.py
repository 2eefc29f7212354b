"""The face's commands end to end (real renders, small images)."""

from __future__ import annotations

import pytest

from fapreview.cli.main import main


def test_mesh_info(capsys):
    assert main(["mesh", "info", "--points"]) == 0
    out = capsys.readouterr().out
    assert "MNS0" in out and "not shown: FAP 65" in out and "2.1" in out
    assert "not shown: FAP 44" not in out  # the head has a tongue


def test_mesh_info_bad_dir(capsys):
    assert main(["mesh", "info", "--mesh", "/nonexistent"]) == 2
    assert "head directory not found" in capsys.readouterr().err


@pytest.mark.render
def test_render_values_reports_unsupported(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["render", "--values", "3:300,raise_l_ear:200", "--size", "64", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "not shown: FAP 65" in err and out.stat().st_size > 1000


@pytest.mark.render
def test_render_word_pair_mode(tmp_path):
    out = tmp_path / "joy.png"
    assert main(["render", "joy", "--mode", "pair", "--size", "64", "-o", str(out)]) == 0
    from PIL import Image

    assert Image.open(out).size == (128, 64)


def test_render_absurd_value_fails_cleanly(tmp_path, capsys):
    assert main(["render", "--values", "31:99999", "-o", str(tmp_path / "x.png")]) == 2
    assert "more than 8 times" in capsys.readouterr().err


@pytest.mark.render
def test_sheet(tmp_path):
    out = tmp_path / "s.png"
    assert main(["sheet", "joy", "--samples", "2", "--size", "48", "-o", str(out)]) == 0
    assert out.stat().st_size > 1000
