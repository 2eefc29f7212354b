"""Issue #21 on the core's commands (5, 9, 20, 22, 23): file arguments that are no regular file
are named for what they are before anything opens them (a named pipe never blocks), outputs
too; an empty range of samples is said as such; ``render`` has one animation option; ``fap
validate --player greta`` says how Greta plays a file written at another rate."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import unicodedata
from pathlib import Path

import pytest

from bad_input_helpers import lexicon_file, word
from fapreview.cli.main import build_parser, main


def refused(capsys, *args):
    """The one line a refused command prints (it must exit with 2 and print nothing else)."""
    assert main(list(args)) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fapreview: error: "), err
    return err[0]


def cli(*argv: str, cwd: Path, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    """The command in a process of its own, so that a hang fails as a timeout."""
    return subprocess.run([sys.executable, "-m", "fapreview", *argv], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout)


# ------------------------------------------------------------------ 5. pipes and devices
@pytest.mark.parametrize("argv, what", [
    (["lexicon", "--lexicon", "pipe"], "lexicon file"),
    (["archetypes", "--library", "pipe"], "library file"),
    (["generate", "depressed", "--add-library", "pipe"], "library file"),
    (["fap", "validate", "pipe"], ".fap file"),
    (["render", "--json", "pipe", "-o", "x.png"], "candidates file"),
])
def test_a_named_pipe_is_refused_at_once(tmp_path, argv, what):
    os.mkfifo(tmp_path / "pipe")
    done = cli(*argv, cwd=tmp_path)  # main: blocked like `cat`, waiting for a writer
    assert done.returncode == 2
    assert done.stderr.strip() == (f"fapreview: error: pipe: cannot read the {what}: it is a "
                                   "named pipe (FIFO), not a regular file (opening it would wait "
                                   "for another program to write to it)")


@pytest.mark.parametrize("path, said", [("/dev/zero", "is a device, not a regular file"),
                                        ("/dev/null", "is a device, not a regular file"),
                                        (".", "is a folder, not a file"),
                                        ("missing.json", "does not exist")])
def test_what_is_no_file_is_named(tmp_path, monkeypatch, capsys, path, said):
    monkeypatch.chdir(tmp_path)
    assert f"{path}: cannot read the lexicon file: it {said}" in refused(
        capsys, "lexicon", "--lexicon", path)


def test_a_symlink_loop_is_named(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    assert "a: cannot read the library file: it is a symbolic link loop" in refused(
        capsys, "archetypes", "--library", "a")


# ----------------------------------------------------------------------------- outputs
@pytest.mark.parametrize("argv", [["render", "depressed", "-o", "pipe"],
                                  ["sheet", "depressed", "-o", "pipe"],
                                  ["render", "depressed", "--animated", "-o", "pipe"]])
def test_an_image_onto_a_named_pipe_is_refused_before_rendering(tmp_path, argv):
    os.mkfifo(tmp_path / "pipe")
    done = cli(*argv, cwd=tmp_path)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.startswith("fapreview: error: pipe ") and "choose another -o" in done.stderr


@pytest.mark.parametrize("out", ["loop", "loop/new", "file/new"])
def test_generate_into_what_cannot_be_a_folder_says_so(tmp_path, monkeypatch, capsys, out):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "loop").symlink_to("loop")
    (tmp_path / "file").write_text("x")
    line = refused(capsys, "generate", "depressed", "-o", out)
    assert ("symbolic link loop" in line or "is a file, not a folder" in line
            or "a part of its path is a file" in line), line
    assert "Not a directory" not in line and "choose another -o" in line


# ---------------------------------------------------------------------- 9. no samples
def test_render_of_a_sample_when_there_are_none_says_so(capsys, tmp_path):
    line = refused(capsys, "render", "depressed", "--samples", "0", "-o", str(tmp_path / "x.png"))
    assert "candidate fear0+sadness0 has no sample 1: it has no samples" in line
    assert "1-0" not in line and "--sample 0 for the range centres" in line


def test_render_of_a_sample_past_the_last_says_how_many(capsys, tmp_path):
    line = refused(capsys, "render", "depressed", "--samples", "1", "--sample", "2", "-o",
                   str(tmp_path / "x.png"))
    assert "has no sample 2: it has sample 1 only" in line


# ------------------------------------------------------------------ 22. one animation option
def test_render_has_one_animation_option():
    commands = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    render = commands.choices["render"]
    animated = [a for a in render._actions if a.dest == "animated"]
    assert len(animated) == 1 and animated[0].option_strings == ["--animated", "--animate"]
    for flag in ("--animate", "--animated"):
        assert render.parse_args(["depressed", flag, "-o", "c.gif"]).animated is True


# ------------------------------------------------------------------ 23. Greta's frame rate
@pytest.mark.parametrize("fps, said", [
    (30, "Greta plays it: at 25 fps, not the 30 fps written: 60 frames last 2.4 s instead of 2 s "
         "(1.20 times as long); write it for Greta at 25 fps"),
    (25, "Greta plays it: at 25 fps, as written"),
])
def test_fap_validate_for_greta_says_how_greta_plays_it(tmp_path, capsys, fps, said):
    out = tmp_path / "o"
    assert main(["generate", "depressed", "--samples", "1", "--animated", "--fps", str(fps),
                 "-o", str(out)]) == 0
    capsys.readouterr()
    assert main(["fap", "validate", "--player", "greta",
                 str(out / "depressed_fear0+sadness0_sample1.fap")]) == 0
    assert said in capsys.readouterr().out


# ------------------------------------------------------------ 1. the command line's words
def test_generate_finds_a_word_typed_in_the_other_form(tmp_path, capsys):
    lexicon = lexicon_file(tmp_path, word(unicodedata.normalize("NFC", "très"), 0.5, -1.0))
    typed = unicodedata.normalize("NFD", "TRÈS")
    assert main(["generate", typed, "--samples", "0", "--lexicon", str(lexicon)]) == 0
    assert capsys.readouterr().out.startswith(unicodedata.normalize("NFC", "très") + " (0.5, -1)")
