"""The engines from the command line: ``export --format`` on both store engines, ``fap convert`` of
a .fap file, a candidates file and an export's profile set, and bad input answered in one line
(exit status 2) with nothing lost."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from engine_helpers import EXPORT_ARGS, Glb, assert_valid, fill
from fapreview.cli.main import main
from fapreview.core.fapfile import read_fap
from fapreview.face.gltf import head_parts, posed
from fapreview.review.store import Store

FAPREVIEW = [sys.executable, "-m", "fapreview"]


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*FAPREVIEW, *args], capture_output=True, text=True, timeout=600)


def _one_line_error(capsys, argv: list[str], *words: str) -> None:
    """``fapreview ARGV`` (in this process) ends with status 2 and one line naming ``words``."""
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.startswith("fapreview: error:")]
    assert len(lines) == 1 and "Traceback" not in err, err
    for word in words:
        assert word in lines[0], lines[0]


@pytest.fixture
def pg_store(pg, lexicon, library):
    """The approved store's content on a fresh database of the tests' PostgreSQL server."""
    name = pg.new_database()
    url = pg.url(name)
    with Store.open(url) as store:
        fill(store, lexicon, library)
    yield url
    pg.server.drop_database(name)


@pytest.mark.slow
def test_a_server_exports_what_the_file_exports(pg_store, exported, tmp_path):
    out = tmp_path / "from-server"
    proc = _run("export", "--db", pg_store, "--reviewer", "lena", "-o", str(out), *EXPORT_ARGS)
    assert proc.returncode == 0, proc.stderr
    assert "with gltf, arkit, facs: approved.glb, arkit.json" in proc.stdout
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in exported.iterdir())
    assert_valid(out / "approved.glb")
    ours, theirs = Glb.read(out / "approved.glb"), Glb.read(exported / "approved.glb")
    assert ours.target_names == theirs.target_names and ours.blob == theirs.blob  # the same geometry
    for name in ("arkit.json", "facs.json"):
        a, b = (json.loads((d / name).read_text())["expressions"] for d in (out, exported))
        assert a == b, name
    assert (out / "surprise-0_livelink.csv").read_bytes() == (exported / "surprise-0_livelink.csv").read_bytes()


def test_an_export_replaces_an_earlier_one_with_engine_files(approved_db, exported, tmp_path):
    out = tmp_path / "again"
    assert main(["export", "--all", "--db", str(approved_db), "-o", str(out), "--format", "arkit", "--each-sample"]) == 0
    assert not (out / "approved.glb").exists()
    for name in ("arkit.json", "joy-0_livelink.csv"):  # the same store gives the same bytes
        assert (out / name).read_bytes() == (exported / name).read_bytes(), name
    assert main(["export", "--all", "--db", str(approved_db), "-o", str(out), "--format", "facs"]) == 0
    assert sorted(p.name for p in out.iterdir() if not p.name.endswith(".fap")) == [
        "facs.csv", "facs.json", "profiles.json", "summary.csv"]


def test_bad_export_requests_are_one_line_and_write_nothing(approved_db, tmp_path, capsys):
    out = tmp_path / "never"
    _one_line_error(capsys, ["export", "--all", "--db", str(approved_db), "-o", str(out), "--format", "gltf,obj"],
                    "--format 'obj'", "fap, gltf, arkit, facs")
    empty = tmp_path / "empty.sqlite3"
    with Store.open(empty):
        pass
    _one_line_error(capsys, ["export", "--all", "--db", str(empty), "-o", str(out), "--format", "gltf"],
                    "nothing is approved")
    _one_line_error(capsys, ["export", "--all", "--db", str(approved_db), "-o", str(out), "--format", "arkit",
                         "--fps", "0"], "frame rate")
    assert not out.exists()
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    _one_line_error(capsys, ["export", "--all", "--db", str(approved_db), "-o", str(foreign), "--format", "gltf"],
                    "not a fapreview export")
    assert [p.name for p in foreign.iterdir()] == ["notes.txt"]


def test_convert_an_animated_fap_file_plays_its_frames(tmp_path, rig):
    made = tmp_path / "made"
    assert main(["generate", "surprise", "--samples", "1", "-o", str(made), "--animated", "--fps", "10"]) == 0
    fap = next(made.glob("*.fap"))
    out = tmp_path / "converted"
    assert main(["fap", "convert", str(fap), "-o", str(out), "--format", "gltf,arkit,facs", "--animated"]) == 0
    seq = read_fap(fap)
    glb_path = next(out.glob("*.glb"))
    assert_valid(glb_path)
    glb = Glb.read(glb_path)
    distinct = {tuple(sorted(f.values.items())) for f in seq.frames if any(f.values.values())}
    assert len(glb.target_names) == len(distinct)
    frame = next(f for f in seq.frames if any(f.values.values()))  # the first frame that moves
    name = f"{seq.name}/frame{frame.number}"
    for got, want in zip(glb.positions(name), head_parts(rig.head, posed(rig, {f: int(v) for f, v in frame.values.items()})[0]), strict=True):
        if want.name == "skin":
            assert np.abs(got - want.positions).max() < 1e-5
    weights = glb.array(glb.gltf.animations[0].samplers[0].output).reshape(len(seq.frames), -1)
    assert (weights.sum(axis=1) == [1.0 if any(f.values.values()) else 0.0 for f in seq.frames]).all()
    rows = (out / f"{seq.name}_livelink.csv").read_text().splitlines()
    assert len(rows) == len(seq.frames) + 1 and rows[1].split(",")[0] == "00:00:00:00.000"
    assert rows[2].split(",")[0] == "00:00:00:03.000"  # 10 fps: a frame every 3/30 s


def test_convert_a_candidates_file_and_an_exports_profile_set(tmp_path, exported, glb):
    result = tmp_path / "depressed.json"
    proc = _run("generate", "depressed", "--samples", "1", "--json")
    result.write_text(proc.stdout)
    out = tmp_path / "candidates"
    assert main(["fap", "convert", str(result), "-o", str(out), "--format", "facs"]) == 0
    facs = json.loads((out / "facs.json").read_text())
    assert [e["name"] for e in facs["expressions"]][0].startswith("depressed/")
    assert {e["kind"] for e in facs["expressions"]} == {"candidate"}
    again = tmp_path / "profiles"
    assert main(["fap", "convert", str(exported / "profiles.json"), "-o", str(again), "--format", "gltf",
                 "--each-sample"]) == 0
    assert_valid(again / "profiles.glb")
    theirs = Glb.read(again / "profiles.glb")
    assert theirs.target_names == glb.target_names
    assert all(np.abs(a - b).max() < 1e-6 for a, b in zip(theirs.positions("joy-0"), glb.positions("joy-0"), strict=True))


def test_bad_conversions_are_one_line_and_lose_nothing(tmp_path, capsys):
    neutral = tmp_path / "neutral.fap"
    neutral.write_text("2.1 still 25 1\n" + " ".join(["0"] * 68) + "\n0\n")
    _one_line_error(capsys, ["fap", "convert", str(neutral), "-o", str(tmp_path / "o1"), "--format", "gltf"],
                    "neutral face")
    other = tmp_path / "other.json"
    other.write_text('{"format": "something-else"}')
    _one_line_error(capsys, ["fap", "convert", str(other), "-o", str(tmp_path / "o2"), "--format", "facs"],
                    "not a .fap file")
    full = tmp_path / "full"
    full.mkdir()
    (full / "keep.txt").write_text("mine")
    good = tmp_path / "good.fap"
    good.write_text("2.1 open 25 1\n0 0 1" + " 0" * 65 + "\n0 300\n")
    _one_line_error(capsys, ["fap", "convert", str(good), "-o", str(full), "--format", "arkit"], "not an empty folder")
    assert [p.name for p in full.iterdir()] == ["keep.txt"]
    _one_line_error(capsys, ["fap", "convert", str(good), "-o", str(tmp_path / "o3")], "--format")
    assert not (tmp_path / "o1").exists() and not (tmp_path / "o2").exists() and not (tmp_path / "o3").exists()
