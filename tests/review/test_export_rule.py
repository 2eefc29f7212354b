"""Issue #21 (6, 21): what an export and a study report write. Every exported `.fap` file carries
its provenance in profiles.json, by one rule (under its profile when its candidate is approved,
else as an entry of its own in ``approved_samples``, which no library loads), and summary.csv
names that entry; and a CSV cell that a spreadsheet would read as a formula is written as text.
On both engines."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from review_helpers import make_result
from study_helpers import two_words
from fapreview.core.library import load_library
from fapreview.review.export import export
from fapreview.review.store import Store
from fapreview.review.study.report import build_report


def _entries_by_file(data: dict) -> dict[str, dict]:
    """Exported file -> the entry of profiles.json that holds its provenance."""
    found: dict[str, dict] = {}
    for profile in data["profiles"]:
        for sample in profile["samples"]:
            if sample["file"] is not None:
                found[sample["file"]] = profile
    for entry in data.get("approved_samples", []):
        found[entry["file"]] = entry
    return found


@pytest.fixture
def judged(store: Store) -> Store:
    """1 (anger0+disgust0) approved, its sample 1/1 approved too and 1/2 with it; 2
    (anger1+disgust0) rejected with 2/2 approved alone (the case of the issue); 3
    (anger2+disgust0) pending with 3/1 approved (so approved, the paper's Fig. 3b); 4 rejected;
    under majority."""
    store.add_result(make_result("suspicious", candidates=4, samples=2, pair=("anger", "disgust")),
                     "lena")
    for who, target, verdict in [("anna", "1", "approve"), ("anna", "1/1", "approve"),
                                 ("anna", "2", "reject"), ("bob", "2", "reject"),
                                 ("anna", "2/2", "approve"), ("anna", "3/1", "approve"),
                                 ("anna", "4", "reject")]:
        store.record_verdict(who, target, verdict)  # type: ignore[arg-type]
    return store


def test_every_exported_file_carries_its_provenance(judged: Store, tmp_path: Path) -> None:
    out = tmp_path / "out"
    export(judged, out)
    data = json.loads((out / "profiles.json").read_text("utf-8"))
    faps = sorted(p.name for p in out.iterdir() if p.suffix == ".fap")
    assert faps == ["suspicious_anger0+disgust0_sample1.fap", "suspicious_anger0+disgust0_sample2.fap",
                    "suspicious_anger1+disgust0_sample2.fap", "suspicious_anger2+disgust0_sample1.fap"]
    by_file = _entries_by_file(data)
    assert sorted(by_file) == faps  # no file without its entry, no entry without its file
    for name, entry in by_file.items():
        provenance = entry["provenance"]
        assert provenance["request"]["term"] == "suspicious" and provenance["trace"]
        assert provenance["candidate"]["key"] in name and provenance["source"]
    alone = by_file["suspicious_anger1+disgust0_sample2.fap"]
    assert alone["id"] == "suspicious_anger1+disgust0_sample2"
    assert alone["provenance"]["kind"] == "approved sample"
    assert "candidate 2 (anger1+disgust0) is rejected" in alone["provenance"]["source"]
    assert alone["sample"]["index"] == 1 and alone["sample"]["status"] == "approved"
    assert alone["review"]["status"] == "rejected"
    assert {(v["reviewer"], v["target"], v["verdict"]) for v in alone["review"]["verdicts"]} == {
        ("anna", "2", "reject"), ("bob", "2", "reject"), ("anna", "2/1", "approve")}
    rows = list(csv.DictReader(io.StringIO((out / "summary.csv").read_text("utf-8"))))
    assert {r["file"]: r["profile_id"] for r in rows} == {
        "suspicious_anger0+disgust0_sample1.fap": "suspicious-0",
        "suspicious_anger0+disgust0_sample2.fap": "suspicious-0",
        "suspicious_anger1+disgust0_sample2.fap": "suspicious_anger1+disgust0_sample2",
        "suspicious_anger2+disgust0_sample1.fap": "suspicious-1"}
    ids = {e["id"] for e in data["profiles"]} | {e["id"] for e in data["approved_samples"]}
    assert all(r["profile_id"] in ids for r in rows)


def test_a_sample_approved_alone_is_never_loaded_as_a_profile(judged: Store, tmp_path: Path) -> None:
    export(judged, tmp_path / "out")
    library = load_library(tmp_path / "out" / "profiles.json")
    assert [p.name for p in library["suspicious"]] == ["suspicious-0", "suspicious-1"]


def test_an_export_of_approved_samples_alone_still_names_each(store: Store, tmp_path: Path) -> None:
    store.add_result(make_result(candidates=1, samples=2), "lena")
    store.record_verdict("anna", "1", "reject")
    store.record_verdict("anna", "1/2", "approve")
    report = export(store, tmp_path / "out")
    data = json.loads((tmp_path / "out" / "profiles.json").read_text("utf-8"))
    assert report.profiles == 0 and data["profiles"] == []
    assert [e["file"] for e in data["approved_samples"]] == list(report.fap_files)


# ------------------------------------------------------------------- 21. formula injection
EVIL = ("=HYPERLINK(\"http://x.example\")", "+1+2", "-2+3", "@SUM(A1)", "\tlead")


@pytest.mark.parametrize("evil", EVIL)
def test_a_comment_that_starts_a_formula_is_text_in_summary_csv(store: Store, tmp_path: Path,
                                                                 evil: str) -> None:
    store.add_result(make_result(candidates=1, samples=1), "lena")
    store.record_verdict("anna", "1", "approve", evil)
    export(store, tmp_path / "out")
    rows = list(csv.reader(io.StringIO((tmp_path / "out" / "summary.csv").read_text("utf-8"))))
    cells = [cell for row in rows for cell in row]
    assert not any(cell.startswith(("=", "+", "-", "@", "\t", "\r")) and not _number(cell)
                   for cell in cells)
    comments = rows[0].index("comments")
    assert rows[1][comments] == f"anna (approve, candidate): {evil}"  # inside a cell: harmless


@pytest.mark.parametrize("evil", ["=cmd|' /C calc'!A0", "@evil", "-x"])
def test_a_reviewer_name_that_starts_a_formula_is_text_in_the_csvs(store: Store, tmp_path: Path,
                                                                   evil: str) -> None:
    store.add_result(make_result(candidates=1, samples=1), "lena")
    store.record_verdict(evil, "1", "approve")
    export(store, tmp_path / "out")
    summary = list(csv.DictReader(io.StringIO((tmp_path / "out" / "summary.csv").read_text())))
    assert summary[0]["reviewers"] == f"'{evil}"
    two_words(store)
    sid = store.studies.create("s", "lena", ["2/1"], panel=[evil], seed=1)
    store.studies.answer(sid, 1, evil, label="depressed", intensity=3, confidence=3)
    files = build_report(store.studies.report_data(sid), figures=False)
    for name in ("answers.csv", "reviewers.csv"):
        rows = list(csv.reader(io.StringIO(files[name].decode("utf-8"))))
        assert [row[rows[0].index("reviewer")] for row in rows[1:]] == [f"'{evil}"], name


def test_numbers_stay_numbers(store: Store, tmp_path: Path) -> None:
    from fapreview.core.generate import Options, Request, generate
    from fapreview.core.lexicon import load_lexicon

    result = generate(Request(None, -0.3, -2.5, options=Options(samples=1)), load_lexicon(),
                      load_library())
    store.add_result(result, "lena")
    store.record_verdict("anna", "1", "approve")
    export(store, tmp_path / "out")
    row = next(csv.DictReader(io.StringIO((tmp_path / "out" / "summary.csv").read_text())))
    assert (row["activation"], row["evaluation"]) == ("-0.3", "-2.5")


def _number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
