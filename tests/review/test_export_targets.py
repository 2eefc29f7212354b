"""The export for each player (generic, xface, greta), the files' names (what they hold, counted
from 1, distinct, stable, ASCII), non-ASCII words, and the comments in summary.csv; on both
engines."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from review_helpers import make_result
from fapreview.core.errors import FapreviewError
from fapreview.core.fapfile import parse_fap, read_fap
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.players import XFACE_ZERO, xface_applies
from fapreview.review.errors import ExportError
from fapreview.review.export import build_export, export
from fapreview.review.policies import parse_policy
from fapreview.review.store import Store


def _names(report) -> list[str]:
    return sorted(report.fap_files)


def test_file_names_say_what_they_hold(store: Store, tmp_path: Path) -> None:
    store.add_result(make_result(candidates=2, samples=2), "anna")
    store.record_verdict("anna", "1/2", "approve")  # the second sample of the first candidate
    store.record_verdict("anna", "2", "approve")
    report = export(store, tmp_path / "out")
    assert _names(report) == ["depressed_fear0+sadness0_sample2.fap",
                              "depressed_fear1+sadness0_sample1.fap",
                              "depressed_fear1+sadness0_sample2.fap"]
    fap = read_fap(tmp_path / "out" / "depressed_fear0+sadness0_sample2.fap")
    assert fap.name == "depressed_fear0+sadness0_sample2" and fap.frames[0].values == {3: 191, 19: -200}
    rows = list(csv.DictReader((tmp_path / "out" / "summary.csv").open(encoding="utf-8")))
    assert [(r["file"], r["sample"]) for r in rows] == [
        ("depressed_fear0+sadness0_sample2.fap", "2"), ("depressed_fear1+sadness0_sample1.fap", "1"),
        ("depressed_fear1+sadness0_sample2.fap", "2")]


def test_the_same_word_asked_twice_gets_distinct_and_stable_names(store: Store, tmp_path: Path) -> None:
    store.add_result(make_result(candidates=1, samples=1), "anna")
    store.add_result(make_result(candidates=1, samples=1), "anna")  # the same word again
    store.record_verdict("anna", "2/1", "approve")
    assert _names(build_export(store, parse_policy(None))) == ["depressed-2_fear0+sadness0_sample1.fap"]
    store.record_verdict("anna", "1/1", "approve")  # the first request's name is its own: stable
    assert _names(build_export(store, parse_policy(None))) == [
        "depressed-2_fear0+sadness0_sample1.fap", "depressed_fear0+sadness0_sample1.fap"]


LEXICON = {"format": "fapreview-lexicon", "version": 1, "entries": [
    {"term": "très inquiet", "activation": 0.5, "evaluation": -2.0, "source": "a test"},
    {"term": "tres inquiet", "activation": 0.6, "evaluation": -2.0, "source": "a test"},
    {"term": "x" * 100, "activation": 0.4, "evaluation": -2.0, "source": "a test"}]}


def test_non_ascii_and_long_words_export(store: Store, tmp_path: Path, library) -> None:
    path = tmp_path / "lexicon.json"
    path.write_text(json.dumps(LEXICON, ensure_ascii=False), "utf-8")
    lexicon = load_lexicon(path)
    for term in ("très inquiet", "tres inquiet", "x" * 100):
        store.add_result(generate(Request(term, options=Options(samples=1)), lexicon, library), "anna")
    for row in store.candidates():
        store.record_verdict("anna", row.id, "approve")
    out = tmp_path / "out"
    report = export(store, out)
    names = _names(report)
    assert len(names) == 12 and all(n.isascii() for n in names)
    assert sum(n.startswith("tres_inquiet_") for n in names) == 4
    assert sum(n.startswith("tres_inquiet-2_") for n in names) == 4
    headers = [(out / n).read_text("ascii").split("\n", 1)[0] for n in names]
    assert all(len(h) <= 78 and h.isascii() for h in headers)  # VREng: 80 bytes with "\n\0"
    assert len(set(headers)) == 12  # the four long ones are cut, and stay distinct
    data = json.loads((out / "profiles.json").read_bytes().decode("utf-8"))
    assert {p["provenance"]["request"]["term"] for p in data["profiles"]} == {
        "très inquiet", "tres inquiet", "x" * 100}
    assert "très inquiet" in (out / "profiles.json").read_text("utf-8")
    rows = list(csv.DictReader((out / "summary.csv").open(encoding="utf-8")))
    assert {r["label"] for r in rows} == {"très inquiet", "tres inquiet", "x" * 100}


def test_xface_export_writes_every_partner(store: Store, tmp_path: Path, lexicon, library) -> None:
    result = generate(Request("depressed", options=Options(samples=1)), lexicon, library)
    store.add_result(result, "anna")
    store.record_verdict("anna", "1/1", "approve")
    generic = export(store, tmp_path / "generic")
    xface = export(store, tmp_path / "xface", player="xface")
    assert _names(generic) == _names(xface)
    values = result.candidates[0].samples[0].values
    assert 5 in values and 52 not in values  # raise_b_midlip without its outer partner
    name = _names(xface)[0]
    as_generic = read_fap(tmp_path / "generic" / name)
    as_xface = read_fap(tmp_path / "xface" / name, player="xface")
    assert xface_applies(as_generic.frames[0].values)[52] == values[5]  # what Xface would show
    assert as_xface.frames[0].values == {**values, 52: XFACE_ZERO}
    assert xface_applies(as_xface.frames[0].values) == as_xface.frames[0].values
    data = json.loads((tmp_path / "xface" / "profiles.json").read_text("utf-8"))
    assert data["export"]["player"] == "xface"


def test_greta_export_refuses_another_frame_rate(store: Store, tmp_path: Path) -> None:
    store.add_result(make_result(candidates=1, samples=1), "anna")
    store.record_verdict("anna", "1", "approve")
    with pytest.raises(ExportError, match="Greta plays every .fap file at 25 fps"):
        export(store, tmp_path / "g", player="greta", fps=30)
    assert not (tmp_path / "g").exists()
    greta = export(store, tmp_path / "g", player="greta", animated=True)
    seq = read_fap(tmp_path / "g" / greta.fap_files[0])
    assert seq.fps == 25 and len(seq.frames) == 13 + 25 + 13
    with pytest.raises(FapreviewError, match="unknown player"):
        build_export(store, parse_policy(None), player="vreng")  # type: ignore[arg-type]


def test_summary_has_the_comments(store: Store, tmp_path: Path) -> None:
    store.add_result(make_result(candidates=1, samples=2), "anna")
    store.record_verdict("anna", "1", "approve", "convincing")
    store.record_verdict("bob", "1/2", "reject", "brows too high")
    store.record_verdict("carl", "1/1", "approve", "Ça va, \"oui\"; très bien")
    export(store, tmp_path / "out")
    rows = list(csv.DictReader((tmp_path / "out" / "summary.csv").open(encoding="utf-8")))
    assert [r["sample"] for r in rows] == ["1"]  # 1/2 is rejected on its own
    assert rows[0]["comments"] == ("anna (approve, candidate): convincing | "
                                   "carl (approve, sample 1): Ça va, \"oui\"; très bien")


def test_frames_past_16_bits_are_refused(store: Store, tmp_path: Path) -> None:
    store.add_result(make_result(candidates=1, samples=1), "anna")
    store.record_verdict("anna", "1", "approve")
    with pytest.raises(ExportError, match="VREng keeps a file's frame count in 16 bits"):
        export(store, tmp_path / "long", animated=True, fps=1000, onset=30, apex=30, offset=30)
    assert not (tmp_path / "long").exists()
    assert parse_fap(build_export(store, parse_policy(None)).contents[
        "depressed_fear0+sadness0_sample1.fap"].decode()).fps == 25


def test_the_command_line_adds_judges_and_exports_a_word_that_is_not_ascii(tmp_path: Path,
                                                                           capsys) -> None:
    from fapreview.cli.main import main

    lexicon = tmp_path / "lexicon.json"
    lexicon.write_text(json.dumps(LEXICON, ensure_ascii=False), "utf-8")
    db, out = str(tmp_path / "r.sqlite3"), tmp_path / "out"
    add = ["review", "add", "très inquiet", "--lexicon", str(lexicon), "--samples", "1",
           "--db", db, "--reviewer", "anna"]
    assert main(add) == 0
    assert "request 1: très inquiet, 4 candidates" in capsys.readouterr().out
    assert main(add) == 2  # the same request again: refused, nothing stored
    err = capsys.readouterr().err
    assert "already stored as request 1" in err and err.rstrip().endswith("(--seed N)")
    assert main(["review", "approve", "1/1", "--db", db, "--reviewer", "anna",
                 "-m", "très bien"]) == 0
    assert main(["export", "--all", "-o", str(out), "--db", db, "--player", "xface"]) == 0
    assert "for Xface" in capsys.readouterr().out
    (fap,) = out.glob("*.fap")
    assert fap.name == "tres_inquiet_anger0+disgust0_sample1.fap"
    assert fap.read_bytes().split(b"\n", 1)[0] == b"2.1 tres_inquiet_anger0+disgust0_sample1 25 1"
    rows = list(csv.DictReader((out / "summary.csv").open(encoding="utf-8")))
    assert rows[0]["label"] == "très inquiet"
    assert rows[0]["comments"] == "anna (approve, sample 1): très bien"
    assert main(["export", "--all", "-o", str(tmp_path / "g"), "--db", db, "--player", "greta",
                 "--fps", "30"]) == 2
    err = capsys.readouterr().err
    assert "Greta plays every .fap file at 25 fps" in err and "(--fps 25 or --player generic)" in err
