"""Corrections from the command line, in process, on both engines: ``review correct`` prints the
new revision's candidate id, which ``review list`` lists and ``review lineage`` / ``review show``
trace; ``archetypes correct`` prints the new profile's name and ``archetypes export`` writes the
library file that ``--library`` and ``--add-library`` load. Bad input: one line naming what is
wrong, exit status 2, nothing stored."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from fapreview.cli.main import main
from fapreview.core.library import load_library
from fapreview.review.store import Store


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def db(target: Path | str, capsys: pytest.CaptureFixture[str],
       monkeypatch: pytest.MonkeyPatch) -> str:
    """A review of depressed (4 candidates of 2 samples; candidate 1: open_jaw [137, 192], lids
    19-22 about [-492, -266]) by the lead lena; the reviewer is anna."""
    monkeypatch.setenv("FAPREVIEW_REVIEWER", "anna")
    assert run(capsys, "review", "add", "depressed", "--samples", "2", "--reviewer", "lena",
               "--db", str(target))[0] == 0
    return str(target)


def test_correct_list_lineage_and_show(db: str, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "review", "correct", "1/2", "--set", "close_t_l_eyelid=-150:-50",
                         "--value", "19=-100", "-m", "eyes open too wide", "--samples", "2",
                         "--seed", "3", "--db", db)
    assert (code, err) == (0, "")
    assert out.splitlines() == [
        "revision stored as candidate 5 (depressed · fear0+sadness0.r1): a revision of candidate 1 "
        "by anna, 3 samples (seed 3, sigma divisor 6)",
        "  FAP 19 (close_t_l_eyelid): [-492, -266] -> [-150, -50]"]
    code, out, _ = run(capsys, "review", "correct", "5", "--drop", "open_jaw", "-m", "no jaw",
                       "--sigma-divisor", "3", "--reviewer", "bob", "--db", db)
    assert code == 0 and out.startswith("revision stored as candidate 6 (depressed · fear0+sadness0.r2)")
    code, out, _ = run(capsys, "review", "list", "--db", db)
    assert [line.split()[:4] for line in out.splitlines()[5:]] == [
        ["5", "1", "depressed", "fear0+sadness0.r1"], ["6", "1", "depressed", "fear0+sadness0.r2"]]
    code, out, _ = run(capsys, "review", "lineage", "6", "--db", db)
    lines = out.splitlines()
    assert code == 0 and lines[0].startswith("lineage: candidate 1 (fear0+sadness0) from the rules, ")
    assert re.fullmatch(r"  revision 1: candidate 5 \(fear0\+sadness0\.r1\) from 1 on sample 1/2 by "
                        r"anna at \S+: 'eyes open too wide'; samples from seed 3, sigma divisor 6",
                        lines[1])
    assert lines[3].startswith("  revision 2: candidate 6 (fear0+sadness0.r2) from 5 by bob at ")
    assert lines[4] == "    FAP 3 (open_jaw): [137, 192] -> -"
    code, out, _ = run(capsys, "review", "show", "6", "--db", db)
    assert code == 0 and out.splitlines()[-5:] == lines
    assert "correction" in out and " dropped" in out  # the FAP table says what the expert did
    code, out, _ = run(capsys, "review", "lineage", "1", "--db", db)
    assert "is the rules' own" in out
    assert run(capsys, "review", "approve", "6", "--db", db)[0] == 0
    code, out, _ = run(capsys, "review", "list", "--status", "approved", "--db", db)
    assert [line.split()[0] for line in out.splitlines()[1:]] == ["6"]


@pytest.mark.parametrize(("argv", "said"), [
    (["1/1", "--set", "3=-10:100"], "unidirectional and cannot go below 0"),
    (["1/1", "--set", "19=-50:-150"], "lower bound -50 is above upper bound -150"),
    (["1/1", "--set", "2=0:10"], "FAP 2 (expression) is high level; a profile holds FAPs 3-68"),
    (["1/1", "--set", "70=0:10"], "FAP 70 does not exist"),
    (["1/1", "--set", "3=100"], "write FAP=LO:HI"),
    (["99", "--set", "3=100:200"], "there is no candidate 99 in"),
    (["1/10", "--set", "3=100:200"], "candidate 1 has no sample 10"),
    (["1/1", "--set", "3=137:192"], "the correction changes nothing"),
    (["1", "--value", "3=150"], "an edited value belongs to a sample: correct a sample, not a whole "
                                "candidate (a target such as 12/1)"),
    (["1/1", "--set", "3=100:200", "--samples", "1001"], "samples per candidate must be 0-1000"),
    (["1/1", "--set", "3=100:200", "--sigma-divisor", "0"], "sigma divisor must be a number from 1"),
    (["1/1", "--set", "3=100:200", "--seed", "-1"], "the seed must be a whole number"),
])
def test_bad_corrections_are_one_line_and_store_nothing(db: str, argv: list[str], said: str,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "review", "correct", *argv, "-m", "why", "--db", db)
    assert (code, out) == (2, "") and err.startswith("fapreview: error: ") and said in err
    assert err.count("\n") == 1
    code, _, err = run(capsys, "review", "correct", "1/1", "--set", "3=100:200", "--db", db)
    assert code == 2 and "a correction needs a reason: say why the profile changes (-m REASON)" in err
    assert run(capsys, "review", "correct", "1/1", "--set", "3=100:200", "-m", "  ", "--db", db)[0] == 2
    with Store.open(db) as store:
        assert store.check().counts["revisions"] == 0 and len(store.candidates()) == 4


def test_archetypes_correct_and_export(db: str, tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "archetypes", "correct", "sadness-0", "--set", "19=20:120",
                       "--set", "20=20:120", "-m", "the lids should droop", "--db", db)
    assert code == 0 and out.splitlines()[:2] == [
        "sadness-0.r1", "  corrected by anna from sadness-0: the lids should droop"]
    code, out, _ = run(capsys, "archetypes", "correct", "sadness-0.r1", "--drop", "31", "-m", "no brow",
                       "--db", db)  # a corrected profile is in the library it corrects from
    assert code == 0 and out.splitlines()[0] == "sadness-0.r2"
    out_file = tmp_path / "corrected.json"
    code, out, _ = run(capsys, "archetypes", "export", "-o", str(out_file), "--db", db)
    assert code == 0 and "2 corrected profile(s) (sadness-0.r1, sadness-0.r2)" in out
    assert [p.name for p in load_library(out_file).all_profiles()] == ["sadness-0.r1", "sadness-0.r2"]
    code, out, _ = run(capsys, "archetypes", "--library", str(out_file))
    assert code == 0 and "corrected by anna from sadness-0.r1: no brow" in out
    code, out, _ = run(capsys, "generate", "depressed", "--pair", "fear,sadness-0.r2",
                       "--add-library", str(out_file))
    assert code == 0 and "candidate fear0+sadness-0.r20: fear P(0) + sadness-0.r2 P(0)" in out
    code, out, _ = run(capsys, "review", "add", "depressed", "--pair", "fear,sadness-0.r1",
                       "--add-library", str(out_file), "--samples", "1", "--db", db)
    assert code == 0 and "fear0+sadness-0.r10" in out


def test_bad_archetype_corrections_store_nothing(db: str, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    for argv, said in ((["nope-0", "--set", "19=0:10"], "has no profile 'nope-0'"),
                       (["sadness-0", "--set", "19=-265:-41"], "the correction changes nothing"),
                       (["sadness-0", "--set", "3=-5:10"], "unidirectional and cannot go below 0"),
                       (["sadness-0", "--drop", "3"], "FAP 3 (open_jaw) is not in 'sadness-0'"),
                       (["sadness-0", "--set", "19=0:10"], "a correction needs a reason")):
        reason = [] if said.startswith("a correction") else ["-m", "why"]
        code, out, err = run(capsys, "archetypes", "correct", *argv, *reason, "--db", db)
        assert (code, out) == (2, "") and said in err, err
    code, _, err = run(capsys, "archetypes", "export", "-o", str(tmp_path / "x.json"), "--db", db)
    assert code == 2 and "no profile of the library has been corrected" in err
    assert not (tmp_path / "x.json").exists()
    with Store.open(db) as store:
        assert store.corrected_profiles() == []
