"""The player targets from the command line (in this process, ``cli_run``): ``generate -o
--player``, ``fap validate --player``, and the file names
``generate -o`` writes (what they hold, samples counted from 1, ASCII for any word)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from cli_run import run_main
from fapreview.core.fapfile import read_fap
from fapreview.core.players import XFACE_ZERO


def run(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    proc = run_main(args)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_generate_out_names_and_xface_target(tmp_path: Path) -> None:
    run("generate", "depressed", "--samples", "2", "-o", str(tmp_path / "g"))
    run("generate", "depressed", "--samples", "2", "--player", "xface", "-o", str(tmp_path / "x"))
    names = sorted(p.name for p in (tmp_path / "g").iterdir())
    assert names[:3] == ["depressed.json", "depressed_fear0+sadness0_sample1.fap",
                         "depressed_fear0+sadness0_sample2.fap"]
    assert names == sorted(p.name for p in (tmp_path / "x").iterdir())
    data = json.loads((tmp_path / "g" / "depressed.json").read_text("utf-8"))
    values = {int(k): v for k, v in data["candidates"][0]["samples"][1]["values"].items()}
    generic = read_fap(tmp_path / "g" / "depressed_fear0+sadness0_sample2.fap")
    xface = read_fap(tmp_path / "x" / "depressed_fear0+sadness0_sample2.fap", player="xface")
    assert generic.name == "depressed_fear0+sadness0_sample2"
    assert generic.frames[0].values == values and 52 not in values
    assert xface.frames[0].values == {**values, 52: XFACE_ZERO}


def test_greta_target_refuses_another_frame_rate_in_one_line(tmp_path: Path) -> None:
    proc = run("generate", "depressed", "--player", "greta", "--fps", "30", "-o",
               str(tmp_path / "g"), check=False)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "Greta plays every .fap file at 25 fps" in proc.stderr and "--fps 25" in proc.stderr
    assert not (tmp_path / "g").exists()
    run("generate", "depressed", "--player", "greta", "--animated", "-o", str(tmp_path / "g"))
    assert read_fap(tmp_path / "g" / "depressed_fear0+sadness0_sample1.fap").fps == 25


def test_fap_validate_reads_as_the_player_does(tmp_path: Path) -> None:
    run("generate", "depressed", "--samples", "1", "--player", "xface", "-o", str(tmp_path))
    fap = str(tmp_path / "depressed_fear0+sadness0_sample1.fap")
    proc = run("fap", "validate", fap, check=False)
    assert proc.returncode == 2 and "not an integer (a file for Xface?" in proc.stderr
    assert "--player xface" in proc.stderr
    out = run("fap", "validate", "--player", "xface", fap).stdout
    assert "valid .fap" in out and "52=1e-30" in out


def test_the_command_line_adds_its_flags_to_the_cores_neutral_messages() -> None:
    proc = run("generate", "depressed", "--pair", "joy,surprise", check=False)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "name another pair, or clamp the point to the arc's nearer end (--pair A1,A2 or " \
           "--clamp)" in proc.stderr
    assert run("generate", "depressed", "--pair", "joy,surprise", "--clamp").returncode == 0
