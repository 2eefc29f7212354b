"""The study as a jsPsych experiment for online raters, in a real browser, and its data back in the
store, on both engines.

One slow end-to-end (the module's fixture, once): ``fapreview study export-web`` writes the
bundle of a study of four items and thirteen controls; headless Chromium opens its index.html from
disk with every request but a file's blocked, and four participants answer: three by key presses
with a confusion worked out by hand, the fourth by buttons, failing the attention check; each
downloads the data as the page offers them. The other tests read those files: imported back (JSON and CSV) they
give the hand-worked rates and kappa exactly beside the lab panel's; bad files get one line each
and store nothing; the bundle says no word, item or file name during the blind phase.

The hand-worked confusion (1/1 and 1/2 meant as depressed D, 2/1 and 2/2 as suspicious S; "neutral"
is N), per online participant:
    1/1: D D D -> 3/3     1/2: D S D -> 2/3     2/1: S S N -> 2/3     2/2: S D S -> 2/3
Fleiss' kappa by hand (n = 3 raters, N = 4 items): P_i = 1, 1/3, 1/3, 1/3, P-bar = 1/2; shares
D 6/12, S 5/12, N 1/12, P_e = 62/144 = 31/72; kappa = (1/2 - 31/72) / (41/72) = 5/41.
Similarity (A, B, C) per item: 1/1 7 5 3 -> 5; 1/2 6 5 4 -> 5; 2/1 5 5 6 -> 5; 2/2 4 5 2 -> 4.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
import shutil
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

from pg_server import Panel
from review_helpers import result_dict
from study_helpers import KAPPA, numbers, run_panel
from web_helpers import ARGS, CHROMIUM, Seen, bundle_study, play
from fapreview.cli.main import main
from fapreview.core.jsonio import result_from_dict
from fapreview.core.library import load_library
from fapreview.review.copy import copy_review
from fapreview.review.export import build_export
from fapreview.review.policies import parse_policy
from fapreview.review.store import Store
from fapreview.review.study.protocol import control_specs
from fapreview.review.study.report_parts import parts
from fapreview.review.study.web.draw import study_digest, token, unseal

D, S, N = "depressed", "suspicious", "neutral"
ONLINE = {"1/1": (D, D, D), "1/2": (D, S, D), "2/1": (S, S, N), "2/2": (S, D, S)}
SIMILARITY = {"1/1": (7, 5, 3), "1/2": (6, 5, 4), "2/1": (5, 5, 6), "2/2": (4, 5, 2)}
RATES = {"1/1": 1.0, "1/2": 2 / 3, "2/1": 2 / 3, "2/2": 2 / 3}
MEDIANS = {"1/1": 5.0, "1/2": 5.0, "2/1": 5.0, "2/2": 4.0}
ONLINE_KAPPA = 5 / 41


def wilson(k: int, n: int) -> tuple[float, float]:
    """Wilson's 95 % interval by its formula (z = 1.959964), apart from the core's code."""
    z, p = 1.959963984540054, k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def distinct_words(store: Store) -> None:
    """Candidates 1 (depressed: 1/1, 1/2) and 2 (suspicious: 2/1, 2/2), as study_helpers'
    two_words makes them, but each sample a face of its own (the script tells the faces apart by
    their pictures, as a participant does)."""
    for word, pair, base in ((D, ("fear", "sadness"), 150), (S, ("anger", "disgust"), 450)):
        raw = result_dict(word, candidates=1, samples=2, pair=pair)
        for i, sample in enumerate(raw["candidates"][0]["samples"]):
            sample["values"] = {"3": base + 120 * i, "19": -200 - 150 * i}
        store.add_result(result_from_dict(raw, "test"), "lena")


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


class WebRun:
    """The module's one browser run: the review file, the bundle, what each participant met and
    the data files they downloaded (participant -> (json, csv))."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.db = folder / "lab.sqlite3"
        self.bundle = folder / "bundle"
        self.data: dict[str, tuple[Path, Path]] = {}
        self.seen: dict[str, Seen] = {}
        self.study: Any = None


def _answers(web: WebRun, who: int, fail_attention: bool = False) -> Any:
    """The answers of participant ``who`` (0-2: A, B, C of the module's confusion)."""
    page = bundle_study(web.bundle)
    digest = page["study"]
    by_stimulus = {t["stimulus"]: t["token"] for t in page["trials"]}
    by_token = {token(digest, t.number): t for t in web.study.trials}

    def answer(phase: str, part: str, stimulus: str | None, word: str | None) -> Any:
        if phase == "attention":
            wanted = page["attention"]
            return next(c for c in page["choices"] if c != wanted) if fail_attention else wanted
        trial = by_token[by_stimulus[str(stimulus)]]
        shows = str(trial.target) if trial.target is not None else None
        if phase == "informed":
            return SIMILARITY[str(shows)][who]
        if part == "intensity":
            return 1 + (who + trial.number) % 5
        if part == "confidence":
            return 1 + (2 * who + trial.number) % 5
        if shows is None:  # a control: every participant recognises it, C takes joy-0 for surprise
            return "surprise" if who == 2 and trial.source["profile"] == "joy-0" else trial.intended
        return ONLINE[shows][who]

    return answer


def _play_all(made: WebRun) -> None:
    """The four participants, one after another in one headless Chromium."""
    from playwright.sync_api import sync_playwright

    downloads = made.folder / "downloads"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            for who, name in enumerate(("ann", "bea", "cid", "dan")):
                folder = downloads / name
                folder.mkdir(parents=True)
                # dan answers by buttons (?responses=buttons), and fails the attention check
                *files, seen = play(browser, made.bundle / "index.html",
                                    _answers(made, min(who, 2) if who < 3 else 0, who == 3), folder,
                                    buttons=who == 3)
                made.data[name] = (files[0], files[1])
                made.seen[name] = seen
        finally:
            browser.close()


@pytest.fixture(scope="module")
def web(tmp_path_factory: pytest.TempPathFactory) -> Iterator[WebRun]:
    made = WebRun(tmp_path_factory.mktemp("web"))
    with Store.open(made.db) as store:
        distinct_words(store)
        store.studies.create("web", "lena", ["1", "2"], controls=control_specs(load_library()),
                             seed=21)
        store.studies.create("other", "lena", ["1"], seed=3)
        made.study = store.studies.get(1)
    assert main(["study", "export-web", "1", "-o", str(made.bundle), "--db", str(made.db),
                 "--all", "--reviewer", "lena", "--size", "128"]) == 0
    # on a thread of its own: Playwright's sync API runs one instance per thread, and another
    # suite's session fixture (the engines' three.js viewer) may hold this thread's open
    with ThreadPoolExecutor(1) as pool:
        pool.submit(_play_all, made).result()
    yield made


@pytest.fixture
def lab(web: WebRun, engine: str, tmp_path: Path, request: pytest.FixtureRequest) -> Iterator[str]:
    """A fresh copy of the web run's review on this test's engine (the same study, so its bundle's
    data are its own)."""
    if engine == "sqlite":
        target = tmp_path / "lab.sqlite3"
        shutil.copy(web.db, target)
        yield str(target)
        return
    pg: Panel = request.getfixturevalue("pg")
    name = pg.new_database()
    with Store.open(web.db, readonly=True) as source:
        copy_review(source, pg.url(name))
    try:
        yield pg.url(name)
    finally:
        pg.server.drop_database(name)


def _csv(path: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(path.read_text("utf-8"))))


def test_the_bundle_ran_to_the_end_from_disk_with_the_network_off(web: WebRun) -> None:
    for name, seen in web.seen.items():
        assert seen.blocked == [] and seen.errors == [], name  # nothing fetched, nothing failed
        assert len(seen.blind) == 17 and len(seen.informed) == 4, name
    by_stimulus = {t["stimulus"]: t["token"] for t in bundle_study(web.bundle)["trials"]}
    assert len(by_stimulus) == 17  # every face a picture of its own (the script tells them apart)
    digest = study_digest(web.study)
    words = {token(digest, t.number): t.intended for t in web.study.items}
    for seen in web.seen.values():  # the informed phase shows each item's own word
        assert all(words[by_stimulus[s]] == w for s, w in seen.informed)


def test_nothing_in_the_bundle_or_the_blind_pages_tells_an_items_word(web: WebRun) -> None:
    files = [p for p in web.bundle.rglob("*") if p.is_file()]
    names = " ".join(str(p.relative_to(web.bundle)) for p in files)
    for said in (D, S, "1/1", "fear0", "sadness0", "joy-0", "control", "item"):
        assert said not in names
    assert all(p.parent.name != "stimuli" or len(p.stem) == 20 for p in files)
    texts = {p.name: p.read_bytes().decode("utf-8", "replace") for p in files
             if p.suffix in (".js", ".html", ".json", ".css", ".txt")}
    page = bundle_study(web.bundle)
    # the items' words are in the choice list (the participant sees it) and nowhere else
    for word in (D, S):
        assert sum(t.count(word) for t in texts.values()) == 1 == json.dumps(page["choices"]).count(word)
    assert "intended" not in texts["study.js"] and '"1/1"' not in texts["study.js"]
    sealed = [t["sealed"] for t in page["trials"]]
    assert len({len(s) for s in sealed}) == 1 and len(set(sealed)) == len(sealed)
    # ... and a participant who reads the script can open them (docs/studies.md says so)
    opened = {t["token"]: unseal(page["key"], t["token"], t["sealed"]) for t in page["trials"]}
    digest = study_digest(web.study)
    assert {opened[token(digest, t.number)]["w"] for t in web.study.items} == {D, S}
    for seen in web.seen.values():  # the pages of the blind phase: the face and the choices only
        for html in seen.blind_pages:
            before = re.split('<div class="fap-choices">|<div id="jspsych-html-button-response-btngroup"',
                              html)[0]  # the page before the choices (keys or buttons)
            assert D not in before and S not in before and "fap-word" not in html
    rows = json.loads(web.data["ann"][0].read_text())
    assert all("fap_word" not in r for r in rows if r.get("fap_phase") != "informed")
    clicked = json.loads(web.data["dan"][0].read_text())
    assert {r["fap_responses"] for r in clicked} == {"buttons"}
    assert {r["trial_type"] for r in clicked if r.get("fap_phase") == "blind"} == {"html-button-response"}


def test_three_participants_give_back_their_rates_and_kappa_beside_the_lab_panel(
        web: WebRun, lab: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    files = [web.data["ann"][0], web.data["bea"][1], web.data["cid"][0], web.data["dan"][1]]
    code, out, err = run(capsys, "study", "import", "1", *map(str, files), "--db", lab,
                         "--all", "--reviewer", "lena")
    assert code == 0, err
    assert "study 1: 3 runs counted, 1 kept apart" in out and "failed the attention check" in err
    with Store.open(lab) as store:
        run_panel(lambda n, who, **kw: store.studies.answer(1, n, who, **kw), numbers(store, 1),
                  informed=False)
        online = {str(t): f.recognised for t, f in store.studies.figures(group="online").items()}
        assert online == pytest.approx(RATES, abs=1e-12)
        status = {str(t): s.status for t, s in
                  store.statuses(policy="recognised[online]>=0.7").items() if "/" in str(t)}
        assert status == {"1/1": "approved", "1/2": "rejected", "2/1": "rejected", "2/2": "rejected"}
        lab_status = {str(t): s.status for t, s in
                      store.statuses(policy="recognised[lab]>=0.6").items() if "/" in str(t)}
        assert lab_status == {"1/1": "approved", "1/2": "approved", "2/1": "approved",
                              "2/2": "rejected"}
        export = build_export(store, parse_policy("recognised[online]>=0.7"))
        tested = json.loads(export.contents["profiles.json"])["profiles"][0]["provenance"]["study"]
        assert tested["online"]["samples"]["0"]["recognition_rate"] == 1.0  # 1/1: 3 of 3
        assert tested["online"]["samples"]["0"]["blind_answers"] == 3
        assert tested["samples"]["0"]["blind_answers"] == 5  # the lab panel's beside it
    code, out, err = run(capsys, "study", "report", "1", "-o", str(tmp_path / "rep"), "--db", lab,
                         "--all", "--reviewer", "lena", "--no-thumbnails")
    assert code == 0, err
    rep = tmp_path / "rep"
    summary = json.loads((rep / "summary.json").read_text())
    assert summary["report"] == "interim"
    # the file holds six digits; the figures behind it are exact
    assert summary["groups"]["online"]["fleiss_kappa"] == pytest.approx(ONLINE_KAPPA, abs=1e-6)
    assert summary["groups"]["lab"]["fleiss_kappa"] == pytest.approx(KAPPA, abs=1e-6)
    with Store.open(lab) as store:
        group = next(p for p in parts(store.studies.report_data(1)) if p.group == "online")
    assert group.results is not None
    estimate = group.results.coefficient("fleiss_kappa").estimate
    assert estimate is not None and estimate.value == pytest.approx(ONLINE_KAPPA, abs=1e-12)
    items = {(r["group"], r["shows"]): r for r in _csv(rep / "items.csv")}
    for shows, rate in RATES.items():
        row = items[("online", shows)]
        k = round(rate * 3)
        assert (int(row["blind_answers"]), int(row["recognised"])) == (3, k)
        assert (float(row["ci95_low"]), float(row["ci95_high"])) == pytest.approx(wilson(k, 3), abs=1e-5)
        assert float(row["similarity_median"]) == MEDIANS[shows]
        assert items[("lab", shows)]["blind_answers"] == "5"
    assert {r["report"] for r in _csv(rep / "items.csv")} == {"interim"}
    people = {r["reviewer"]: r for r in _csv(rep / "reviewers.csv") if r["group"] == "online"}
    assert len(people) == 3 and all(p.startswith("p-") for p in people)
    assert sorted(p["catch_correct"] + "/" + p["catch_trials"] for p in people.values()) == [
        "12/13", "13/13", "13/13"]
    excluded = _csv(rep / "excluded.csv")
    assert len(excluded) == 1 and excluded[0]["attention"] == "failed"
    html = (rep / "report.html").read_text()
    assert "lab: Wilson 95 %" in html and "online: Wilson 95 %" in html and "INTERIM" in html
    assert '<img src="groups.png"' in html and (rep / "groups.png").stat().st_size > 1000


def _state(target: str) -> tuple[int, int, bool]:
    with Store.open(target) as store:
        runs = store.db.read(lambda tx: int(tx.execute("SELECT count(*) FROM online_runs").fetchone()[0]))
        answers = store.db.read(lambda tx: int(tx.execute("SELECT count(*) FROM online_answers").fetchone()[0]))
        return runs, answers, store.check().ok


def _edited(source: Path, out: Path, edit: Any) -> Path:
    rows = json.loads(source.read_text())
    edit(rows)
    out.write_text(json.dumps(rows))
    return out


def test_each_bad_data_file_is_one_line_and_nothing_is_stored(
        web: WebRun, lab: str, engine: str, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    good, good_csv = web.data["ann"]
    truncated = tmp_path / "truncated.json"
    truncated.write_bytes(good.read_bytes()[: len(good.read_bytes()) // 2])
    cut_csv = tmp_path / "cut.csv"
    cut_csv.write_text(good_csv.read_text()[: len(good_csv.read_text()) * 2 // 3])

    def nine(rows: list[dict[str, Any]]) -> None:
        row = next(r for r in rows if r.get("fap_part") == "intensity")
        row["fap_value"], row["response"] = 9, "9"

    def swapped(rows: list[dict[str, Any]]) -> None:
        blind = [i for i, r in enumerate(rows) if r.get("fap_phase") == "blind"]
        a, b = blind[:3], blind[3:6]
        rows[a[0]:a[-1] + 1], rows[b[0]:b[-1] + 1] = [rows[i] for i in b], [rows[i] for i in a]

    impossible = _edited(web.data["bea"][0], tmp_path / "nine.json", nine)
    reordered = _edited(web.data["cid"][0], tmp_path / "order.json", swapped)
    before = _state(lab)
    cases = [
        ([truncated], "truncated.json: not whole jsPsych JSON"),
        ([cut_csv], "cut.csv: line"),
        ([impossible], "intensity 9 is impossible (a whole number 1-5)"),
        ([reordered], "its faces are not in the orders its seed draws"),
        ([good, good_csv], "(json) too (the same data twice)"),  # one run as JSON and as CSV
    ]
    for files, message in cases:
        code, out, err = run(capsys, "study", "import", "1", *map(str, files), "--db", lab,
                             "--all", "--reviewer", "lena")
        assert (code, out) == (2, "") and message in err and err.count("\n") == 1, (files, err)
    code, out, err = run(capsys, "study", "import", "2", str(good), "--db", lab, "--all",
                         "--reviewer", "lena")
    assert code == 2 and "data of study 1's bundle" in err and "not study 2's" in err
    assert _state(lab) == before  # nothing of it stored
    # four bad files at once: one line each, and the good one beside them is not stored either
    code, out, err = run(capsys, "study", "import", "1", str(truncated), str(impossible),
                         str(reordered), str(web.data["dan"][0]), str(cut_csv), "--db", lab,
                         "--all", "--reviewer", "lena")
    assert code == 2 and err.count("\n") == 4 and err.count("fapreview: error:") == 4
    assert _state(lab) == before
    assert run(capsys, "study", "import", "1", str(good), "--db", lab, "--all", "--reviewer", "lena")[0] == 0
    code, out, err = run(capsys, "study", "import", "1", str(good_csv), "--db", lab, "--all",
                         "--reviewer", "lena")
    assert code == 2 and f"was imported already (from {good.name} (json) on" in err and err.count("\n") == 1
    assert _state(lab)[0] == before[0] + 1
    # a reviewer's view imports nothing (on a server a reviewer's role neither: test_study_close.py)
    code, _, err = run(capsys, "study", "import", "1", str(web.data["bea"][0]), "--db", lab,
                       "--reviewer", "ben")
    assert code == 2 and ("importing online runs into study 1 is the lead's, and ben reads the "
                          "review as a reviewer (--all: the lead's view") in err
    assert _state(lab)[0] == before[0] + 1


def test_a_closed_study_takes_no_more_runs_and_a_copy_carries_them(
        web: WebRun, lab: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(capsys, "study", "import", "1", str(web.data["ann"][0]), "--db", lab,
               "--all", "--reviewer", "lena")[0] == 0
    with Store.open(lab) as store:
        store.studies.close(1, "lena")
    code, _, err = run(capsys, "study", "import", "1", str(web.data["bea"][0]), "--db", lab,
                       "--all", "--reviewer", "lena")
    assert code == 2 and "study 1 is closed (on " in err and _state(lab)[0] == 1
    assert "; closed on " in run(capsys, "study", "status", "1", "--db", lab, "--all")[1]
    with Store.open(lab) as store:  # a verified copy: the runs, their answers, the closing
        copied = copy_review(store, tmp_path / "copy.sqlite3")
    assert (copied.counts["online_runs"], copied.counts["study_closures"]) == (1, 1)
    assert copied.counts["online_answers"] == 17 + 4


def test_either_engine_exports_the_same_study(web: WebRun, lab: str, tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "bundle"
    code, _, err = run(capsys, "study", "export-web", "1", "-o", str(out), "--db", lab,
                          "--all", "--reviewer", "lena", "--size", "64", "--buttons")
    assert code == 0, err
    ours, theirs = bundle_study(out), bundle_study(web.bundle)
    assert ours["study"] == theirs["study"] == study_digest(web.study)  # the data import either way
    assert ours["responses"] == "buttons" and ours["key"] != theirs["key"]  # a new key per export
    assert [t["token"] for t in ours["trials"]] == [t["token"] for t in theirs["trials"]]
    assert ({str(p.relative_to(out)) for p in out.rglob("*") if "stimuli" not in p.parts}
            == {str(p.relative_to(web.bundle)) for p in web.bundle.rglob("*") if "stimuli" not in p.parts})
    code, _, err = run(capsys, "study", "export-web", "1", "-o", str(out), "--db", lab,
                       "--all", "--reviewer", "lena")
    assert code == 2 and "is not a new or empty folder" in err


def test_a_clip_study_exports_each_faces_clip(tmp_path: Path) -> None:
    from fapreview.core.animation import Timing
    from fapreview.face.clip import read_frames

    db = tmp_path / "clip.sqlite3"
    with Store.open(db) as store:
        distinct_words(store)
        store.studies.create("clip", "lena", ["1/2"], mode="clip", seed=1)
    out = tmp_path / "bundle"
    assert main(["study", "export-web", "1", "-o", str(out), "--db", str(db), "--all", "--reviewer", "lena",
                 "--size", "64"]) == 0
    page = bundle_study(out)
    (stimulus,) = [t["stimulus"] for t in page["trials"]]
    assert page["mode"] == "clip" and stimulus.startswith("stimuli/") and stimulus.endswith(".mp4")
    frames = read_frames(out / stimulus)
    assert len(frames) == Timing().n_frames and frames[0].shape[:2] == (64, 64)
