"""Export: only what is approved, per policy, byte-identical twice, loadable as a library, and all
or nothing, even when the disk fills up."""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import pytest

from review_helpers import PYTHON, make_result, snapshot
from fapreview.core.fapfile import read_fap
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.review.errors import ExportError
from fapreview.review.export import build_export, export
from fapreview.review.policies import parse_policy
from fapreview.review.store import Store


@pytest.fixture
def judged(store: Store) -> Store:
    """Candidate 1 approved by 2 of 3; 2 approved by 1 alone; 3 rejected; 4 pending with sample
    4/2 approved and 4/1 rejected (the paper's Fig. 3b/3c); 5 rejected, its sample 5/1 approved."""
    store.add_result(make_result(candidates=5, samples=2), "anna")
    for who, target, verdict in [
        ("anna", "1", "approve"), ("bob", "1", "approve"), ("carl", "1", "reject"),
        ("anna", "2", "approve"),
        ("anna", "3", "approve"), ("anna", "3", "reject"),  # a change of mind
        ("anna", "4/1", "reject"), ("anna", "4/2", "approve"),
        ("bob", "5", "reject"), ("bob", "5/1", "approve"),
        ("anna", "1/2", "reject"), ("bob", "1/2", "reject"),
    ]:
        store.record_verdict(who, target, verdict)  # type: ignore[arg-type]
    return store


def test_only_approved_items_are_exported(judged: Store, tmp_path: Path) -> None:
    out = tmp_path / "out"
    report = export(judged, out)
    names = sorted(p.name for p in out.iterdir())
    assert names == ["depressed_fear0+sadness0_sample1.fap", "depressed_fear1+sadness0_sample1.fap",
                     "depressed_fear1+sadness0_sample2.fap", "depressed_fear3+sadness0_sample2.fap",
                     "depressed_fear4+sadness0_sample1.fap", "profiles.json", "summary.csv"]
    assert report.profiles == 3
    data = json.loads((out / "profiles.json").read_text())
    assert [p["provenance"]["candidate"]["store_id"] for p in data["profiles"]] == [1, 2, 4]
    assert [p["id"] for p in data["profiles"]] == ["depressed-0", "depressed-1", "depressed-2"]
    first = data["profiles"][0]
    assert first["faps"] == {"3": [160, 230], "19": [-310, -110]}
    assert first["review"]["tally"] == {"approvals": 2, "rejections": 1, "skips": 0}
    # profiles.json names targets by the store's key (Target.key): "1/1" is index 1, judged as 1/2
    assert {(v["reviewer"], v["target"], v["verdict"]) for v in first["review"]["verdicts"]} == {
        ("anna", "1", "approve"), ("bob", "1", "approve"), ("carl", "1", "reject"),
        ("anna", "1/1", "reject"), ("bob", "1/1", "reject")}
    assert first["provenance"]["request"]["term"] == "depressed"
    assert first["provenance"]["lexicon_digest"] == "a" * 64
    assert [s["file"] for s in first["samples"]] == ["depressed_fear0+sadness0_sample1.fap", None]
    rows = list(csv.DictReader((out / "summary.csv").open()))
    assert [r["file"] for r in rows] == [n for n in names if n.endswith(".fap")]
    assert rows[-1]["candidate_status"] == "rejected" and rows[-1]["profile_id"] == ""
    fap = read_fap(out / "depressed_fear3+sadness0_sample2.fap")
    assert len(fap.frames) == 1 and dict(fap.frames[0].values) == {3: 191, 19: -203}


def test_the_profile_set_loads_back_as_a_library(store: Store, tmp_path: Path) -> None:
    lexicon, library = load_lexicon(), load_library()
    store.add_result(generate(Request("depressed", options=Options(samples=2)), lexicon, library), "anna")
    store.add_result(generate(Request(None, 0.4, -2.1, options=Options(samples=1)), lexicon, library), "anna")
    store.record_verdict("anna", "1", "approve")
    store.record_verdict("anna", "3/2", "approve")
    store.record_verdict("anna", "5", "approve")
    export(store, tmp_path / "out")
    approved = load_library(tmp_path / "out" / "profiles.json")
    assert {a: [p.name for p in ps] for a, ps in approved.items()} == {
        "depressed": ["depressed-0", "depressed-1"], "ae_0.4_-2.1": ["ae_0.4_-2.1-0"]}
    assert approved["depressed"][0].faps == store.candidate(1).candidate.faps
    assert approved["depressed"][0].provenance["kind"] == "approved"


@pytest.mark.parametrize(("policy", "profiles"), [
    ("majority", [1, 2, 4]), ("unanimous", [2, 4]), ("at-least-2", [1]), ("at-least-3", None)])
def test_policy_variants(judged: Store, tmp_path: Path, policy: str, profiles: list[int] | None) -> None:
    if profiles is None:
        with pytest.raises(ExportError, match="nothing is approved under the at-least-3 policy"):
            export(judged, tmp_path / "out", policy)
        assert not (tmp_path / "out").exists()
        return
    export(judged, tmp_path / "out", policy)
    data = json.loads((tmp_path / "out" / "profiles.json").read_text())
    assert [p["provenance"]["candidate"]["store_id"] for p in data["profiles"]] == profiles
    assert data["export"]["policy"] == policy


def test_reexport_is_byte_identical_and_replaces_the_old_export(judged: Store, tmp_path: Path) -> None:
    export(judged, tmp_path / "a")
    export(judged, tmp_path / "b")
    first = snapshot(tmp_path / "a")
    assert first == snapshot(tmp_path / "b")
    export(judged, tmp_path / "a")
    assert snapshot(tmp_path / "a") == first
    judged.undo("bob")  # both rejections of 1/2 undone: it follows its approved candidate again
    judged.undo("anna")
    export(judged, tmp_path / "a")
    assert "depressed_fear0+sadness0_sample2.fap" in snapshot(tmp_path / "a")
    judged.record_verdict("bob", "2", "reject")  # candidate 2 no longer approved
    export(judged, tmp_path / "a")
    assert not any(name.startswith("depressed_fear1+") for name in snapshot(tmp_path / "a"))
    assert sorted(p.name for p in tmp_path.iterdir() if p.is_dir()) == ["a", "b"]  # no temporary folders


def test_animated_export(judged: Store, tmp_path: Path) -> None:
    export(judged, tmp_path / "anim", animated=True, fps=25, onset=0.2, apex=0.4, offset=0.2)
    fap = read_fap(tmp_path / "anim" / "depressed_fear1+sadness0_sample2.fap")
    assert len(fap.frames) == 5 + 10 + 5
    assert dict(fap.frames[0].values) == {3: 0, 19: 0}
    assert max(f.values[3] for f in fap.frames) == 191
    assert json.loads((tmp_path / "anim" / "profiles.json").read_text())["export"]["animated"] is True


def test_a_folder_of_other_files_is_not_replaced(judged: Store, tmp_path: Path) -> None:
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    with pytest.raises(ExportError, match="not a fapreview export .thesis.tex"):
        export(judged, out)
    assert snapshot(out) == {"thesis.tex": snapshot(out)["thesis.tex"]}
    (out / "thesis.tex").unlink()
    export(judged, out)  # an empty folder is fine
    assert (out / "profiles.json").exists()


_FULL_DISK = r"""
import os, resource, signal, sys
from fapreview.review.store import Store
from fapreview.review.export import export
from fapreview.review.errors import ExportError
store = Store.open(sys.argv[1], readonly=True)  # opened before the limit: SQLite's files are not ours to cut
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)   # writing past the limit then fails with EFBIG
limit = int(sys.argv[3])
resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
try:
    export(store, sys.argv[2])
except ExportError as err:
    print(err)
    sys.exit(3)
"""


@pytest.mark.parametrize("engine", ["sqlite"], indirect=True)  # about files, not the engine
@pytest.mark.parametrize("existing", [False, True])
def test_a_full_disk_leaves_no_partial_files(judged: Store, tmp_path: Path, existing: bool) -> None:
    """RLIMIT_FSIZE caps every file this process writes: the small .fap files fit, profiles.json
    does not, as on a disk that fills up half-way through the export."""
    files = build_export(judged, parse_policy(None)).contents
    small = max(len(v) for k, v in files.items() if k.endswith(".fap"))
    assert small < len(files["profiles.json"])
    out = tmp_path / "out"
    before: dict[str, str] = {}
    if existing:
        judged.record_verdict("dave", "2", "reject")  # a different earlier export to keep
        export(judged, out)
        judged.undo("dave")
        before = snapshot(out)
    limit = (small + len(files["profiles.json"])) // 2
    done = subprocess.run([PYTHON, "-c", _FULL_DISK, str(judged.path), str(out), str(limit)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 3, done.stderr
    assert "no space left" in done.stdout and "nothing was written" in done.stdout
    assert judged.path is not None  # a file
    db_name = judged.path.name
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != db_name
                  and not p.name.startswith(db_name)) == (["out"] if existing else [])
    assert (snapshot(out) if existing else {}) == before


@pytest.mark.parametrize("engine", ["sqlite"], indirect=True)
def test_a_real_full_disk(judged: Store, tmp_path: Path) -> None:
    """The same on a small tmpfs (needs root and mount; skipped elsewhere)."""
    mount = tmp_path / "tiny"
    mount.mkdir()
    files = build_export(judged, parse_policy(None)).contents
    size_kb = max(8, sum(len(v) for v in files.values()) // 2 // 1024)  # about half of what is needed
    result = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size_kb}k", "tmpfs", str(mount)],
                            capture_output=True, text=True)
    if result.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {result.stderr.strip()}")
    try:
        with pytest.raises(ExportError, match="no space left"):
            export(judged, mount / "out")
        assert list(mount.iterdir()) == []
    finally:
        subprocess.run(["umount", str(mount)], check=False)


def test_an_approved_intermediate_combines_with_an_archetype(tmp_path) -> None:
    # The paper's future work: export an approved depressed, then build a point between it and
    # anger from that export added to the packaged archetypes.
    import json
    import os
    import subprocess
    import sys

    db, out = tmp_path / "r.sqlite3", tmp_path / "approved"

    def cli(*args: str) -> subprocess.CompletedProcess:
        proc = subprocess.run([sys.executable, "-m", "fapreview", *args], capture_output=True,
                              text=True, timeout=120, env={**os.environ, "FAPREVIEW_DB": str(db)})
        assert proc.returncode == 0, proc.stderr
        return proc

    cli("review", "add", "depressed", "--samples", "1", "--reviewer", "ann")
    cli("review", "approve", "1/1", "--reviewer", "ann")
    cli("export", "--all", "--all", "-o", str(out))
    data = cli("generate", "suspicious", "--pair", "depressed,anger", "--samples", "0",
               "--add-library", str(out / "profiles.json"), "--json").stdout
    result = json.loads(data)
    assert result["context"]["pair"] == ["depressed", "anger"]
    assert 0 <= result["context"]["t"] <= 1
    cand = result["candidates"][0]
    assert cand["pair"] == ["depressed", "anger"] and cand["faps"]
    proc = subprocess.run([sys.executable, "-m", "fapreview", "generate", "suspicious",
                           "--add-library", str(out / "profiles.json"),
                           "--add-library", str(out / "profiles.json")],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "already in the library" in proc.stderr
