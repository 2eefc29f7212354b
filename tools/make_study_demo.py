"""The demo study of the user guide (docs/studies.md; its pictures docs/app-study.png,
docs/app-results.png, docs/study-*.png): depressed's and suspicious's candidates, the controls, a panel of five of whom four answer by script (seeded, with a
plausible confusion: not a real panel's answers), every answer through the store's API.

    .venv/bin/python -m tools.make_study_demo /tmp/demo.sqlite3
    .venv/bin/fapreview study report 1 -o /tmp/report --db /tmp/demo.sqlite3
    xvfb-run -a -s "-screen 0 1280x1024x24" .venv/bin/python -m fapreview.app --db /tmp/demo.sqlite3 \
        --study 1 --reviewer ada --screenshot docs/app-study.png
    xvfb-run -a -s "-screen 0 1280x1024x24" .venv/bin/python -m fapreview.app --db /tmp/demo.sqlite3 \
        --reviewer lena --screenshot docs/app-results.png --show results
"""
from __future__ import annotations

import random
import sys

from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.review.store import Store
from fapreview.review.study.protocol import control_specs

#: What the scripted reviewers choose for each intended word (drawn at random from the list).
NEAR = {"depressed": ["depressed"] * 4 + ["sadness", "sadness", "fear", "none of these"],
        "suspicious": ["suspicious"] * 4 + ["anger", "anger", "disgust", "depressed"]}


def make(db: str) -> int:
    """The demo study in a new database ``db``; its id."""
    lex, lib = load_lexicon(), load_library()
    rng = random.Random(4)
    with Store.open(db) as s:
        for word, seed in (("depressed", 1), ("suspicious", 2)):
            s.add_result(generate(Request(word, options=Options(samples=2, seed=seed)), lex, lib), "lena")
        ids = [r.id for r in s.candidates()]
        sid = s.studies.create("pilot 1", "lena", [str(ids[i]) for i in (0, 1, 4, 5)],
                               controls=control_specs(lib), panel=["ada", "ben", "cy", "dee", "eve"],
                               seed=11, library_digest=lib.digest)
        study = s.studies.get(sid)
        for who in ("ben", "cy", "dee", "eve"):  # ada has not started: the study mode's screenshot
            session = s.studies.start(sid, who).session
            assert session is not None
            for n in session.blind:
                t = study.trial(n)
                label = rng.choice(NEAR.get(t.word, [t.word] * 7 + ["none of these"]))
                s.studies.answer(sid, n, who, label=label, intensity=rng.randint(2, 5),
                                 confidence=rng.randint(2, 5), seconds=round(rng.uniform(2, 9), 2))
            for n in session.informed:
                s.studies.answer(sid, n, who, similarity=rng.randint(3, 7),
                                 seconds=round(rng.uniform(1, 4), 2))
    return sid


if __name__ == "__main__":
    print(make(sys.argv[1]))
