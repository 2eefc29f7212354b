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


@pytest.mark.render
def test_render_a_fap_file_past_what_the_head_shows_warns_naming_each_fap(tmp_path, capsys):
    from fapreview.core.fapfile import format_static
    from fapreview.core.faps import FAPS

    values = {f: i.practical_range[1] for f, i in FAPS.items() if i.practical_range and i.practical_range[1] > 0}
    fap = tmp_path / "all_max.fap"
    fap.write_text(format_static("all_max", values))
    assert main(["render", "--fap", str(fap), "--size", "64", "-o", str(tmp_path / "x.png")]) == 0
    err = capsys.readouterr().err
    for f in (3, 27, 41, 61):
        assert f"warning: FAP {f} ({FAPS[f].name}) = {values[f]} is past what this head can show" in err, f
    assert "it would show " in err and ": drawn at " in err  # FAPs that fold the face together


@pytest.mark.render
def test_sheet_warns_about_what_the_head_draws_otherwise(tmp_path, capsys):
    import json

    from fapreview.core.library import load_library

    doc = load_library().to_dict()
    joy = next(p for p in doc["profiles"] if p["id"] == "joy-0")
    joy["faps"]["41"] = joy["faps"]["42"] = [560, 640]  # a cheek lift into the eye
    lib = tmp_path / "lib.json"
    lib.write_text(json.dumps(doc))
    out = tmp_path / "s.png"
    assert main(["sheet", "joy", "--samples", "1", "--size", "48", "--no-wrinkles", "--library", str(lib),
                 "-o", str(out)]) == 0
    assert "lift_l_cheek" in capsys.readouterr().err


@pytest.mark.render
def test_render_animate_writes_the_clip_of_the_animated_fap(tmp_path, capsys):
    from fapreview.core.animation import Timing
    from fapreview.face.clip import read_frames

    timing = Timing(10, 0.2, 0.1, 0.2)
    for name in ("clip.gif", "clip.mp4", "frames"):
        out = tmp_path / name
        assert main(["render", "depressed", "--animate", "--fps", "10", "--onset", "0.2", "--apex",
                     "0.1", "--offset", "0.2", "--size", "48", "-o", str(out)]) == 0
        assert f"{timing.n_frames} frames at 10 fps" in capsys.readouterr().out
        frames = read_frames(out, fps=10)
        assert len(frames) == timing.n_frames and frames[0].shape == (48, 48, 3)
        assert not (frames[timing.apex_frame] == frames[0]).all()  # the apex is not neutral


@pytest.mark.parametrize("args, message", [
    (["-o", "clip.avi"], "a clip is .mp4, .gif or a folder"),
    (["--fps", "0", "-o", "clip.gif"], "frame rate"),
    (["--onset", "-1", "-o", "clip.gif"], "onset must be 0-60 seconds"),
])
def test_render_animate_refuses_bad_clips_before_rendering(tmp_path, capsys, args, message):
    args = [a if not a.startswith("clip") else str(tmp_path / a) for a in args]
    assert main(["render", "depressed", "--animate", *args]) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def _strong_joy(tmp_path):
    import json

    from fapreview.core.library import load_library

    doc = load_library().to_dict()
    joy = next(p for p in doc["profiles"] if p["id"] == "joy-0")
    joy["faps"]["41"] = joy["faps"]["42"] = [760, 840]  # a cheek lift into the eye
    lib = tmp_path / "lib.json"
    lib.write_text(json.dumps(doc))
    return lib


def test_generate_and_review_add_say_what_the_head_will_reduce(tmp_path, capsys):
    lib = _strong_joy(tmp_path)
    assert main(["generate", "joy", "--samples", "2", "--library", str(lib)]) == 0
    err = capsys.readouterr().err
    assert "warning: candidate joy0, sample " in err
    assert "FAP 41 (lift_l_cheek) = " in err and "is past what this head can show" in err
    assert "(reduced in 2 of 2)" in err
    db = str(tmp_path / "r.sqlite3")
    assert main(["review", "add", "joy", "--samples", "1", "--library", str(lib), "--db", db,
                 "--reviewer", "anna"]) == 0
    assert "FAP 42 (lift_r_cheek) = " in capsys.readouterr().err
    # the packaged library's profiles are drawn as asked: nothing to say
    assert main(["generate", "joy", "--samples", "2"]) == 0
    assert "past what this head can show" not in capsys.readouterr().err


def test_corrections_say_what_the_head_will_reduce_before_they_are_stored(tmp_path, capsys):
    db = str(tmp_path / "r.sqlite3")
    assert main(["review", "add", "joy", "--samples", "1", "--db", db, "--reviewer", "anna"]) == 0
    capsys.readouterr()
    assert main(["review", "correct", "1/1", "--set", "41=760:840", "--value", "41=800",
                 "-m", "more", "--samples", "2", "--db", db, "--reviewer", "anna"]) == 0
    err = capsys.readouterr().err
    assert "warning: the revision of candidate 1, " in err
    assert "FAP 41 (lift_l_cheek) = " in err and "(reduced in 3 of 3)" in err  # edited + 2 fresh
    assert main(["archetypes", "correct", "joy-0", "--set", "42=760:840", "-m", "more", "--db", db,
                 "--reviewer", "anna"]) == 0
    err = capsys.readouterr().err
    assert "warning: the correction of joy-0, its range" in err and "FAP 42 (lift_r_cheek) = " in err
