"""``fapreview study ...`` as a panel uses it: a scripted panel answering through ``study answer``
with a confusion worked out by hand gets back its recognition rates, kappa and alpha from
``study report``; the report is the same bytes from either engine; ``study next`` shows the face
and never the word in the blind phase; each bad input is one line with exit status 2."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from cli_run import run_main
from pg_server import Panel
from review_helpers import snapshot
from study_helpers import ALPHA, KAPPA, PANEL, RATES, numbers, run_panel, two_words
from fapreview.cli.main import main
from fapreview.review.store import Store


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _panel_study(db: str, informed: bool = True) -> int:
    """The hand-worked study (study_helpers) on ``db``, answered through ``study answer``."""
    with Store.open(db) as store:
        two_words(store)
    done = run_main(["study", "create", "hand-worked", "--items", "1", "2", "--panel", ",".join(PANEL),
                     "--seed", "7", "--db", db, "--reviewer", "lena"])
    assert done.returncode == 0, done.stderr
    sid = int(done.stdout)
    with Store.open(db) as store:
        by = numbers(store, sid)

    def answer(number: int, who: str, **fields: object) -> None:
        argv = ["study", "answer", str(sid), str(number), "--reviewer", who, "--db", db]
        for name, value in fields.items():
            argv += [f"--{name}", str(value)]
        done = run_main(argv)
        assert done.returncode == 0, done.stderr

    run_panel(answer, by, informed)
    return sid


@pytest.fixture(scope="module")
def reports(pg: Panel, tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Path]]:
    """The hand-worked study and its ``study report`` on each engine, made once for this file (the
    report's bootstrap and figures are its slow part): {engine: the report's folder}."""
    tmp = tmp_path_factory.mktemp("study-reports")
    name = pg.new_database()
    try:
        made = {}
        for engine, db in (("sqlite", str(tmp / "lab.sqlite3")), ("postgresql", pg.url(name))):
            assert _panel_study(db) == 1
            out = tmp / engine
            done = run_main(["study", "report", "--all", "1", "-o", str(out), "--db", db])
            assert done.returncode == 0, done.stderr
            made[engine] = out
            (tmp / f"{engine}.txt").write_text(done.stdout)
            (tmp / f"{engine}.db").write_text(db)
        yield made
    finally:
        pg.server.drop_database(name)


def _csv(path: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(path.read_text("utf-8"))))


@pytest.mark.parametrize("engine", ["sqlite", "postgresql"])
def test_a_scripted_panel_gets_back_its_rates_kappa_and_alpha(reports: dict[str, Path], engine: str) -> None:
    rep = reports[engine]
    out = (rep.parent / f"{engine}.txt").read_text()
    db = (rep.parent / f"{engine}.db").read_text()
    assert ("40 answers in 20 rows of answers.csv (a row per reviewer and face); Fleiss' kappa "
            "0.231, Krippendorff's alpha (nominal) 0.269") in out
    assert len(_csv(rep / "answers.csv")) == 20
    assert sorted(p.name for p in rep.iterdir()) == [
        "agreement.png", "answers.csv", "confusion.png", "items.csv", "recognition.png",
        "report.html", "reviewers.csv", "summary.json", "thumb-001.png", "thumb-002.png",
        "thumb-003.png", "thumb-004.png", "times.png"]
    summary = json.loads((rep / "summary.json").read_text())
    assert summary["fleiss_kappa"] == pytest.approx(KAPPA, abs=1e-6)
    assert summary["krippendorff_alpha_nominal"] == pytest.approx(ALPHA, abs=1e-6)
    low, high = summary["fleiss_kappa_ci95"]
    assert low <= summary["fleiss_kappa"] <= high
    rates = {i["shows"]: i["recognition_rate"] for i in summary["items"]}
    assert rates == pytest.approx(RATES)
    assert summary["confusion"]["items"] == {
        "rows": ["depressed", "suspicious"],
        # the CLI's default distractors (the lexicon's two words nearest the items')
        "columns": ["depressed", "disgusted", "guilty", "suspicious", "neutral", "none of these"],
        "counts": [[7, 0, 0, 2, 0, 1], [2, 0, 0, 7, 0, 1]]}
    answers = _csv(rep / "answers.csv")
    assert len(answers) == 20 and {a["reviewer"] for a in answers} == set(PANEL)
    eve = next(a for a in answers if a["reviewer"] == "eve" and a["shows"] == "1/1")
    assert (eve["chosen"], eve["recognised"], eve["similarity"], eve["seconds"]) == ("none of these", "0", "2", "6")
    people = {r["reviewer"]: r for r in _csv(rep / "reviewers.csv")}
    # by hand: ada agrees with the others' majority on 1/1 and 2/1, not on 2/2 (1/2 is a tie): 2/3
    assert float(people["ada"]["agreement_with_rest"]) == pytest.approx(2 / 3, abs=1e-5)
    assert float(people["eve"]["agreement_with_rest"]) == pytest.approx(1 / 3, abs=1e-5)
    items = {r["shows"]: r for r in _csv(rep / "items.csv")}
    assert items["1/1"]["similarity_median"] == "6" and items["2/2"]["most_chosen"] == "depressed"
    html = (rep / "report.html").read_text()
    assert '<img src="confusion.png"' in html and "hand-worked" in html
    with Store.open(db) as store:  # each face: its thumbnail and its word, as rendered
        by = numbers(store, 1)
        values = store.studies.get(1).trial(by["2/1"]).values
    row = next(r for r in html.split("<tr>") if f'src="thumb-{by["2/1"]:03d}.png"' in r)
    assert "<td>2/1</td><td>suspicious</td>" in row
    from fapreview.face.render import RenderRequest, RenderService
    with RenderService() as service:
        wanted = service.render(RenderRequest(values=tuple(values.items()), size=128)).image
        neutral = service.render(RenderRequest(size=128)).image
    thumb = np.asarray(Image.open(rep / f"thumb-{by['2/1']:03d}.png").convert("RGB")).astype(int)
    assert np.abs(thumb - wanted).mean() < 0.5 < np.abs(thumb - neutral).mean()
    image = Image.open(rep / "confusion.png")
    assert image.size == (1000, 550) and "Software" not in image.info


def test_the_report_is_the_same_bytes_from_either_engine(reports: dict[str, Path]) -> None:
    assert snapshot(reports["sqlite"]) == snapshot(reports["postgresql"])


def test_study_next_shows_the_face_never_the_word_and_then_nothing(tmp_path: Path,
                                                                   capsys: pytest.CaptureFixture[str]) -> None:
    from fapreview.face.render import RenderRequest, RenderService

    db = str(tmp_path / "r.sqlite3")
    with Store.open(db) as store:
        two_words(store)
    assert run(capsys, "study", "create", "one", "--items", "1/2", "--seed", "1", "--db", db)[0] == 0
    cache = tmp_path / "cache"
    code, out, _ = run(capsys, "study", "next", "1", "--reviewer", "ada", "--cache", str(cache), "--db", db)
    number, path = out.split()
    assert code == 0 and number == "1" and "depressed" not in out
    with Store.open(db) as store:
        values = store.studies.get(1).trial(1).values
        assert values == store.candidate(1).samples[1].sample.values
    with RenderService() as service:
        wanted = service.render(RenderRequest(values=tuple(values.items()), size=512)).image
        neutral = service.render(RenderRequest(size=512)).image
    shown = np.asarray(Image.open(path).convert("RGB")).astype(int)
    assert shown.shape == (512, 512, 3)
    assert np.abs(shown - wanted).mean() < 0.5 < np.abs(shown - neutral).mean()
    again = run(capsys, "study", "next", "1", "--reviewer", "ada", "--cache", str(cache), "--db", db)[1]
    assert again == out and len(list(cache.iterdir())) == 1  # rendered once
    assert run(capsys, "study", "answer", "1", "1", "--reviewer", "ada", "--label", "depressed",
               "--intensity", "3", "--confidence", "4", "--db", db)[0] == 0
    code, out, _ = run(capsys, "study", "next", "1", "--reviewer", "ada", "--cache", str(cache), "--db", db)
    assert out == f"1 {path} depressed\n"  # the informed phase: the intended word is its point
    assert run(capsys, "study", "answer", "1", "1", "--reviewer", "ada", "--similarity", "6", "--db", db)[0] == 0
    assert run(capsys, "study", "next", "1", "--reviewer", "ada", "--cache", str(cache), "--db", db)[1] == ""


def test_list_and_status_say_who_stands_where(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    db = str(tmp_path / "r.sqlite3")
    Store.open(db).close()
    assert run(capsys, "study", "list", "--all", "--db", db)[1] == "no studies\n"
    _panel_study(db, informed=False)
    code, out, _ = run(capsys, "study", "list", "--all", "--db", db)
    assert out.splitlines()[1].split() == ["1", "hand-worked", "still", "4", "0", "20", "ada,", "ben,",
                                           "cy,", "dee,", "eve"]
    out = run(capsys, "study", "status", "--all", "1", "--db", db)[1]
    assert "  ada              blind 4/4, informed 0/4: in the informed phase" in out


def test_each_bad_input_is_one_line_with_status_2_and_nothing_is_lost(tmp_path: Path,
                                                                      capsys: pytest.CaptureFixture[str]) -> None:
    db = str(tmp_path / "r.sqlite3")
    with Store.open(db) as store:
        two_words(store)
    assert run(capsys, "study", "create", "s", "--items", "1", "--panel", "ada", "--seed", "2", "--db", db)[0] == 0
    base = ["--db", db, "--reviewer", "ada"]
    good = ["--label", "depressed", "--intensity", "3", "--confidence", "3"]
    assert run(capsys, "study", "answer", "1", "1", *base, *good)[0] == 0
    cases = [
        (["study", "answer", "1", "2", "--db", db, "--reviewer", "bob", *good], "bob is not on the panel"),
        (["study", "answer", "1", "9", *base, *good], "study 1 has no item 9"),
        (["study", "answer", "1", "2", *base, "--label", "angry", "--intensity", "3", "--confidence", "3"],
         "label 'angry' is not in study 1's choice list"),
        (["study", "answer", "1", "2", *base, "--label", "depressed", "--intensity", "7", "--confidence", "3"],
         "intensity is a whole number 1-5, not 7"),
        (["study", "answer", "1", "1", *base, *good], "answered item 1 of study 1 in the blind phase already"),
        (["study", "answer", "1", "2", *base, "--similarity", "5"], "similarity is the informed phase"),
        (["study", "answer", "1", "2", *base, "--similarity", "0"], "similarity is a whole number 1-7, not 0"),
        (["study", "answer", "4", "1", *base, *good], "there is no study 4"),
        (["study", "create", "t", "--items", "7", "--db", db], "there is no candidate 7"),
        (["study", "report", "--all", "3", "-o", str(tmp_path / "r"), "--db", db],
         "there is no study 3 in"),
    ]
    for argv, message in cases:
        code, out, err = run(capsys, *argv)
        assert (code, out) == (2, "") and message in err and err.count("\n") == 1, (argv, err)
    assert run(capsys, "study", "create", "empty", "--items", "2/1", "--db", db)[0] == 0
    code, _, err = run(capsys, "study", "report", "--all", "2", "-o", str(tmp_path / "r"), "--db", db)
    assert code == 2 and "study 2 has no answers yet; there is nothing to report" in err
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "keep.txt").write_text("mine")
    code, _, err = run(capsys, "study", "report", "--all", "1", "-o", str(tmp_path / "full"), "--db", db)
    assert code == 2 and "is not a new or empty folder" in err
    assert (tmp_path / "full" / "keep.txt").read_text() == "mine" and not (tmp_path / "r").exists()
    with Store.open(db) as store:
        assert len(store.studies.answers(1)[1]) == 1 and store.check().ok


def test_a_clip_study_gives_the_animated_expression_to_watch(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    from fapreview.core.animation import Timing
    from fapreview.face.clip import read_frames
    from fapreview.face.render import RenderRequest, RenderService

    db = str(tmp_path / "r.sqlite3")
    with Store.open(db) as store:
        two_words(store)
    assert run(capsys, "study", "create", "clip", "--items", "2/2", "--clip", "--seed", "1", "--db", db)[0] == 0
    out = run(capsys, "study", "next", "1", "--reviewer", "ada", "--cache", str(tmp_path / "c"), "--db", db)[1]
    number, path = out.split()
    assert path.endswith(".mp4") and "suspicious" not in path
    frames = read_frames(path)
    timing = Timing()
    assert len(frames) == timing.n_frames
    with Store.open(db) as store:
        values = store.studies.get(1).trial(int(number)).values
    with RenderService() as service:
        apex = service.render(RenderRequest(values=tuple(values.items()), size=512)).image
        neutral = service.render(RenderRequest(size=512)).image
    first, peak = (np.asarray(frames[i]).astype(int) for i in (0, timing.apex_frame))
    apex, neutral = apex.astype(int), neutral.astype(int)
    moved = np.abs(apex - neutral).max(axis=2) > 30  # where the expression changes the face

    def off(a: np.ndarray, b: np.ndarray) -> float:
        return float(np.abs(a - b)[moved].mean())

    assert moved.sum() > 1000
    assert off(peak, apex) < off(peak, neutral) / 3  # the apex frame shows the item (H.264: lossy)
    assert off(first, neutral) < off(first, apex) / 3  # the clip starts from the neutral face
