"""The study mode and the Results tab in real widgets: the face alone (rendered, checked by its
pixels), number keys that store each answer before the next face, the word only in the informed
phase, the study taken from the review window's Study menu, a clip that plays, and the results
with the report's figures."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLabel, QMessageBox, QTableWidget

from fapreview.app.model.ports import RenderKey
from fapreview.app.model.study_ports import TrialView
from fapreview.app.model.study_session import StudySession
from fapreview.app.widgets.study_mode import StudyWindow
from fapreview.core.generate import Options, Request, generate


@pytest.fixture
def study(store, lexicon, library) -> int:
    store.store.add_result(generate(Request("depressed", options=Options(samples=2)), lexicon, library),
                           "lena")
    return store.store.studies.create("s", "lena", ["1"], seed=2)


def _pixels(image) -> np.ndarray:
    image = image.convertToFormat(image.Format.Format_RGB888)
    raw = np.frombuffer(image.constBits(), np.uint8, count=image.bytesPerLine() * image.height())
    return raw.reshape(image.height(), image.bytesPerLine())[:, :image.width() * 3].astype(int)


def on(s: StudySession) -> TrialView:
    """The trial on screen."""
    assert s.trial is not None
    return s.trial


def _window(qtbot, store, study, render, errors, name="kim") -> StudyWindow:
    window = StudyWindow(StudySession(store.studies(), study, name), render, errors)
    qtbot.addWidget(window)
    window.show()
    return window


def test_the_face_alone_and_number_keys_that_store_each_answer(qtbot, store, study, render, errors):
    window = _window(qtbot, store, study, render, errors)
    s = window.session
    qtbot.waitUntil(lambda: window.face.showing_wanted, timeout=30000)
    wanted = render.submit(RenderKey.of(on(s).values, "front", 512, "plain")).result(timeout=30)
    neutral = render.submit(RenderKey.neutral("front", 512)).result(timeout=30)
    shown = _pixels(window.face.image)
    assert np.abs(shown - _pixels(wanted.image)).mean() < 0.5 < np.abs(shown - _pixels(neutral.image)).mean()
    assert not window.findChildren(QTableWidget)  # no FAP table, no trace
    words = [w.text() for w in window.findChildren(QLabel)] + [window.windowTitle()]
    assert not any("depressed" in t for t in words)  # the word is only one of the choices
    assert [b.text() for b in window.buttons] == ["1   depressed", "2   neutral", "3   none of these"]
    first = on(s).number
    with qtbot.waitSignal(window.answered):
        for key in (Qt.Key.Key_1, Qt.Key.Key_4, Qt.Key.Key_2):
            qtbot.keyClick(window, key)
    answer, = store.store.studies.answers(study)[1]
    assert (answer.number, answer.label, answer.intensity, answer.confidence) == (first, "depressed", 4, 2)
    assert on(s).number != first and window.face.wanted == s.still_key()
    qtbot.mouseClick(window.buttons[1], Qt.MouseButton.LeftButton)  # a click is a key too
    assert s.picked == {"label": "neutral"} and "label: neutral" in window.picked.text()
    qtbot.keyClick(window, Qt.Key.Key_Backspace)
    assert s.picked == {}
    for key in (Qt.Key.Key_2, Qt.Key.Key_1, Qt.Key.Key_1):
        qtbot.keyClick(window, key)
    assert on(s).phase == "informed" and "“depressed”" in window.prompt.text()
    assert [b.text().split()[0] for b in window.buttons] == [str(n) for n in range(1, 8)]
    assert errors.messages == []


def test_a_clip_study_plays_frame_after_frame(qtbot, store, lexicon, library, render, errors):
    store.store.add_result(generate(Request("worried", options=Options(samples=1)), lexicon, library), "lena")
    sid = store.store.studies.create("clip", "lena", ["1"], mode="clip", seed=1)
    window = _window(qtbot, store, sid, render, errors)
    seen: set = set()

    def several_frames() -> bool:
        if window.face.showing_wanted:
            seen.add(window.face.key)
        return len(seen) >= 3

    qtbot.waitUntil(several_frames, timeout=60000)
    assert seen <= set(window.session.player.frames) and window.timer.isActive()


def test_the_study_menu_takes_a_study_and_the_results_tab_shows_it(qtbot, make_window, store, study,
                                                                  render, errors):
    main = make_window(store, render, reviewer="kim")
    study_window = main.panel.take_study(study)
    assert study_window is not None and not main.isVisible() and study_window.isFullScreen()
    for _ in range(2):
        for key in (Qt.Key.Key_1, Qt.Key.Key_3, Qt.Key.Key_3):
            qtbot.keyClick(study_window, key)
    qtbot.keyClick(study_window, Qt.Key.Key_Escape)
    assert main.isVisible() and main.panel.study is None
    for who, labels in (("amy", ("depressed", "depressed")), ("bo", ("depressed", "none of these"))):
        for n, label in zip((1, 2), labels, strict=True):
            store.store.studies.answer(study, n, who, label=label, intensity=2, confidence=2, seconds=1.0)
    main.show_results()
    results = main.panel.results
    assert main.tabs.currentWidget() is results and results.chooser.count() == 1
    # open, its report is the lead's only: kim reads a sentence, no figure
    assert "study 1 is open: its interim report is the lead's, and kim reads" in results.text.text()
    assert results.images == []
    main.set_reviewer("lena")  # who stored the review's first request: its lead
    main.toggle_lead_view(True)
    main.panel.question.button(QMessageBox.StandardButton.Yes).click()
    assert "interim: the study is open" in results.text.text().lower() and len(results.images) == 4
    main.toggle_lead_view(False)  # lena as a reviewer again: the interim report is not hers
    main.show_results()
    assert "study 1 is open: its interim report is the lead's" in results.text.text()
    assert results.images == []
    store.store.studies.close(study, "lena")
    main.show_results()
    assert "s (study 1): 6 answers, 2 items" in results.text.text()
    assert "final: the study is closed" in results.text.text()
    assert "fleiss kappa:" in results.text.text() and "recognised" in results.text.text()
    assert [p.size().toTuple() for p in results._pictures] == [(1000, 550)] * 4  # as drawn...
    width = results.scroll_area.viewport().width() - 24
    assert all(label.pixmap().width() == min(1000, max(200, width)) for label in results.images)
    assert errors.messages == []


def test_fapreview_app_study_shows_the_study_mode_alone(tmp_path, lexicon, library):
    """``fapreview-app --study ID``, a real process: the study mode and nothing else, its face
    rendered (the grab's centre is the head's skin, not the dark window)."""
    import os
    import subprocess
    import sys

    from PySide6.QtGui import QImage

    from fapreview.review.store import Store

    db, shot = tmp_path / "s.sqlite3", tmp_path / "study.png"
    with Store.open(db) as store:
        store.add_result(generate(Request("depressed", options=Options(samples=1)), lexicon, library), "lena")
        store.studies.create("app", "lena", ["1"], panel=["ada"], seed=1)
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    done = subprocess.run([sys.executable, "-m", "fapreview.app", "--db", str(db), "--study", "1",
                           "--reviewer", "ada", "--screenshot", str(shot), "--timeout", "60"],
                          capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0, done.stderr
    image = QImage(str(shot))
    assert (image.width(), image.height()) == (1280, 1024)
    centre = image.pixelColor(640, 450)
    assert centre.red() > 150 and centre.red() > centre.blue()  # skin, under the prompt's question
    with Store.open(db) as store:
        assert store.studies.progress(1, "ada").session is not None  # started: the order is recorded
