"""Issue #13, "Bad input never gets in": the command line's side (generate, fap validate, and the
argument checks of render and sheet). A refusal is one line on stderr and exit status 2; a legal but
odd input runs, with a warning."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys

import pytest

from fapreview.cli.main import main

MASK3 = " ".join(["0", "0", "1"] + ["0"] * 65)


def refused(capsys, *args):
    """The one line a refused command prints (it must exit with 2 and print nothing else)."""
    assert main(list(args)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("fapreview: error: ")
    return err[0]


@pytest.mark.parametrize("args, message", [
    (["generate", "--ae", "99,99"], "outside Whissell's scale"),
    (["generate", "--ae", "1e308,1e308"], "outside Whissell's scale"),
    (["generate", "--ae", "0,-2", "--activation", "signed"], "neutral face"),
    (["generate", "--ae", "0,-2", "--activation", "magnitude"], "neutral face"),
    (["generate", ""], "the word is empty"),
    (["generate", "  "], "the word is empty"),
    (["generate", "depressed", "--length-factor", "1e300"], "length factor"),
    (["generate", "depressed", "--length-factor", "-inf"], "length factor"),
    (["generate", "depressed", "--sigma-divisor", "1e-300"], "sigma divisor"),
    (["generate", "depressed", "--seed", "1" + "0" * 30], "seed"),
    (["generate", "depressed", "--samples", "-1"], "samples"),
    (["render", "depressed", "--heatmap", "--heat-max", "nan", "-o", "x.png"], "--heat-max"),
    (["render", "depressed", "--heatmap", "--heat-max", "inf", "-o", "x.png"], "--heat-max"),
    (["render", "depressed", "--heatmap", "--heat-max", "-1", "-o", "x.png"], "--heat-max"),
    (["render", "depressed", "--heatmap", "--heat-max", "0", "-o", "x.png"], "--heat-max"),
    (["render", "depressed", "--size", "0", "-o", "x.png"], "--size"),
    (["render", "depressed", "--candidate", "-1", "-o", "x.png"], "no candidate '-1'"),
    (["render", "--values", "3:\u0661\u0662", "-o", "x.png"], "not an integer"),
    (["render", "--values", "3:1_000", "-o", "x.png"], "not an integer"),
    (["render", "--values", "\u00b2:5", "-o", "x.png"], "not a FAP number"),
    (["render", "--values", "3:100000000000000000000000", "-o", "x.png"], "more than 8 times"),
    (["sheet", "depressed", "--size", "100000", "-o", "x.png"], "--size"),
])
def test_bad_arguments_get_one_line(capsys, tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    assert message in refused(capsys, *args)
    assert not (tmp_path / "x.png").exists()


def test_an_empty_word_is_not_sent_to_the_nearest_words(capsys):
    assert "did you mean" not in refused(capsys, "generate", "")


def test_a_point_on_fears_angle_says_so(capsys):
    assert main(["generate", "--ae", "1.4,-2.0", "--samples", "0"]) == 0
    out = capsys.readouterr().out
    assert "same category as fear" in out and "note: the point lies on fear's angle" in out
    assert "[400, 560]" in out  # fear P(0)'s own open_jaw, not halved by rule 4


# ----------------------------------------------------------------------------- generate -o
def test_generate_checks_everything_before_writing(capsys, tmp_path):
    out = tmp_path / "new" / "folder"
    assert "frame rate" in refused(capsys, "generate", "depressed", "-o", str(out), "--fps", "0")
    assert not (tmp_path / "new").exists()
    assert "onset" in refused(capsys, "generate", "depressed", "-o", str(out), "--animated",
                              "--onset", "-1")
    assert list(tmp_path.iterdir()) == []


def test_generate_makes_a_new_folder_whole(tmp_path):
    out = tmp_path / "out"
    assert main(["generate", "depressed", "--samples", "1", "-o", str(out)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no hidden leftovers
    assert len(list(out.glob("*.fap"))) >= 1 and (out / "depressed.json").exists()


def test_generate_writes_files_readable_by_all_like_export(tmp_path):
    # A subprocess with umask 022, the usual one, so 0644 is what open() would give.
    subprocess.run([sys.executable, "-m", "fapreview", "generate", "depressed", "--samples", "1",
                    "-o", str(tmp_path / "out")], check=True, capture_output=True,
                   preexec_fn=lambda: os.umask(0o022), timeout=60)
    modes = {p.name: stat.S_IMODE(p.stat().st_mode) for p in (tmp_path / "out").iterdir()}
    assert modes and set(modes.values()) == {0o644}, modes


def test_generate_writes_a_word_that_is_not_ascii(tmp_path):
    lex = tmp_path / "lex.json"
    lex.write_text(json.dumps({"format": "fapreview-lexicon", "entries": [
        {"term": "d\u00e9prim\u00e9", "activation": -0.3, "evaluation": -2.5, "source": "ours",
         "pair": ["fear", "sadness"]}]}), encoding="utf-8")
    out = tmp_path / "out"
    assert main(["generate", "d\u00e9prim\u00e9", "--lexicon", str(lex), "--samples", "1",
                 "-o", str(out)]) == 0
    (data,) = out.glob("*.json")
    assert json.loads(data.read_text("utf-8"))["request"]["term"] == "d\u00e9prim\u00e9"


def test_implausible_ranges_are_warned_about(capsys, tmp_path):
    lib = tmp_path / "lib.json"
    lib.write_text(json.dumps({"format": "fapreview-library", "profiles": [
        {"id": f"{a}-0", "archetype": a, "index": 0, "faps": {"3": [1700, 1800]},
         "provenance": {"source": "a test"}} for a in ("fear", "sadness")]}))
    assert main(["generate", "depressed", "--library", str(lib), "--samples", "0"]) == 0
    err = capsys.readouterr().err
    assert "fapreview: warning: candidate fear0+sadness0: FAP 3 (open_jaw)" in err
    assert "far outside" in err


# ----------------------------------------------------------------------------- fap validate
@pytest.mark.parametrize("text, message", [
    (f"nan x 25 1\n{MASK3}\n0 100\n", "version"),
    (f"2.1 x 29.97 1\n{MASK3}\n0 100\n", "frame rate"),
    (f"2.1 x 1e300 1\n{MASK3}\n0 100\n", "frame rate"),
    (f"2.1 x 25 1\n{MASK3}\n0 2147483648\n", "bound"),
    (f"2.1 x 25 1\n{MASK3}\n0 100\n\n", ":4: blank line at the end"),
])
def test_fap_validate_refuses_what_the_writer_never_writes(capsys, tmp_path, text, message):
    f = tmp_path / "f.fap"
    f.write_text(text)
    assert message in refused(capsys, "fap", "validate", str(f))


def test_fap_validate_warns_about_the_high_level_faps(capsys, tmp_path):
    mask = " ".join(["0", "1", "1"] + ["0"] * 65)
    f = tmp_path / "hl.fap"
    f.write_text(f"2.1 x 25 1\n{mask}\n0 1 40 0 0 0 0 100\n")
    assert main(["fap", "validate", str(f)]) == 0
    captured = capsys.readouterr()
    assert "valid .fap" in captured.out
    assert "fapreview: warning: FAP 2 (expression)" in captured.err


@pytest.mark.render
def test_render_names_the_high_level_faps_it_does_not_show(capsys, tmp_path):
    mask = " ".join(["0", "1", "1"] + ["0"] * 65)
    f = tmp_path / "hl.fap"
    f.write_text(f"2.1 x 25 1\n{mask}\n0 1 40 0 0 0 0 100\n")
    assert main(["render", "--fap", str(f), "--size", "32", "-o", str(tmp_path / "x.png")]) == 0
    assert "not shown: FAP 2 (expression)" in capsys.readouterr().err
