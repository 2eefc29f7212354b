"""docs/web-study.png and docs/study-groups.png: the demo study (tools/make_study_demo.py: its lab
panel's four scripted reviewers), exported with ``fapreview study export-web``, played in headless
Chromium from disk by six scripted online participants (each answer seeded by the participant,
the face and the question, so the figures are the same whatever orders the page draws; a
plausible confusion, not a real panel's answers; the sixth fails the attention check), imported
back, closed, and its report opened in Chromium for the side-by-side table.

    .venv/bin/python -m tools.make_web_study_demo /tmp/webdemo docs
"""
from __future__ import annotations

import random
import sys
from pathlib import Path
from typing import Any

from fapreview.cli.main import main
from fapreview.review.store import Store
from fapreview.review.study.web.draw import token
from tools.make_study_demo import NEAR, make

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "review"))
from web_helpers import ARGS, CHROMIUM, bundle_study, play  # the tests' player


def _participant(study: Any, bundle: Path, seed: int, fail: bool) -> Any:
    page = bundle_study(bundle)
    by_stimulus = {t["stimulus"]: t["token"] for t in page["trials"]}
    by_token = {token(page["study"], t.number): t for t in study.trials}
    def answer(phase: str, part: str, stimulus: str | None, word: str | None) -> Any:
        if phase == "attention":
            return next(c for c in page["choices"] if c != page["attention"]) if fail else page["attention"]
        trial = by_token[by_stimulus[str(stimulus)]]
        # drawn per participant, face and question: the same answers whatever order the page drew
        rng = random.Random(f"{seed}:{trial.number}:{part}")
        if phase == "informed":
            return rng.randint(3, 7)
        if part != "label":
            return rng.randint(2, 5)
        return rng.choice(NEAR.get(trial.intended, [trial.intended] * 7 + ["none of these"]))

    return answer


def build(folder: Path, docs: Path) -> None:
    from playwright.sync_api import sync_playwright

    folder.mkdir(parents=True, exist_ok=True)
    db = folder / "demo.sqlite3"
    sid = make(str(db))
    bundle = folder / "bundle"
    assert main(["study", "export-web", str(sid), "-o", str(bundle), "--db", str(db),
                 "--all", "--reviewer", "lena", "--size", "384"]) == 0
    with Store.open(db) as store:
        study = store.studies.get(sid)
    files = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        for who in range(6):
            out = folder / f"p{who}"
            out.mkdir(exist_ok=True)
            shot = docs / "web-study.png" if who == 0 else None
            data, _, _ = play(browser, bundle / "index.html",
                              _participant(study, bundle, 100 + who, who == 5), out, screenshot=shot)
            files.append(str(data))
        lead = ["--db", str(db), "--all", "--reviewer", "lena"]  # the lead's view, recorded
        assert main(["study", "import", str(sid), *files, *lead]) == 0
        assert main(["study", "close", str(sid), *lead]) == 0
        report = folder / "report"
        assert main(["study", "report", str(sid), "-o", str(report), "--db", str(db),
                     "--reviewer", "lena"]) == 0
        page = browser.new_page(viewport={"width": 1250, "height": 900})
        page.goto((report / "report.html").as_uri())
        table = page.locator("h2:text('Each face, group by group') + table")
        table.screenshot(path=str(docs / "study-groups.png"))
        browser.close()


if __name__ == "__main__":
    build(Path(sys.argv[1]), Path(sys.argv[2]))
