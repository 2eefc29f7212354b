"""``fapreview-app --study ID``: the study mode alone, full screen, for a panel member. No review
window at all (no words, traces or FAP tables anywhere on the screen), the reviewer from
``--reviewer``, ``$FAPREVIEW_REVIEWER`` or asked; the study resumes where they were.

Composition only, as :mod:`fapreview.app.main` is: the store adapter, the render port, the
session model and the study window.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from PySide6.QtWidgets import QApplication

    from .adapters.render import RenderAdapter
    from .widgets.errors import ErrorChannel
    from .widgets.study_mode import StudyWindow


def _reviewer(args: argparse.Namespace, names: list[str], db: str) -> str | None:
    name = args.reviewer or os.environ.get("FAPREVIEW_REVIEWER")
    if name:
        return name
    from .widgets.reviewer_dialog import ReviewerDialog

    dialog = ReviewerDialog(names, db)
    return dialog.chosen() if dialog.exec() else None


def run_study(args: argparse.Namespace, app: QApplication, render: RenderAdapter | None,
              errors: ErrorChannel) -> int:
    """Take study ``args.study`` until the window closes; 2 when it cannot start (said why)."""
    from PySide6.QtWidgets import QMessageBox

    from ..core.errors import FapreviewError
    from .adapters.store import StoreAdapter
    from .model.study_session import StudySession
    from .widgets.study_mode import StudyWindow

    try:
        store = StoreAdapter.open(args.db)
    except FapreviewError as err:
        QMessageBox.critical(None, "fapreview study", str(err))
        print(f"fapreview-app: {err}", file=sys.stderr)
        return 2
    try:
        name = _reviewer(args, store.reviewers(), str(store.path))
        if name is None:
            return 2
        session = StudySession(store.studies(), args.study, name)
        window = StudyWindow(session, render, errors)
        errors.show_in(window)
        status = {"code": 0}
        if args.screenshot:
            _screenshot(window, args, app, status)
            window.resize(1280, 1024)
            window.show()
        else:
            window.showFullScreen()
        window.activateWindow()
        app.exec()
        return status["code"]
    except FapreviewError as err:  # a reviewer not on the panel, no such study...
        QMessageBox.critical(None, "fapreview study", str(err))
        print(f"fapreview-app: {err}", file=sys.stderr)
        return 2
    finally:
        store.close()


def _screenshot(window: StudyWindow, args: argparse.Namespace, app: QApplication,
                status: dict[str, int]) -> None:
    """Save a grab once the face on screen is rendered (or after --timeout, exit status 1)."""
    from PySide6.QtCore import QTimer

    def grab(ok: bool) -> None:
        window.grab().save(args.screenshot)
        status["code"] = 0 if ok else 1
        app.quit()

    def poll() -> None:
        if window.face.showing_wanted or window.session.done:
            QTimer.singleShot(300, lambda: grab(True))
        else:
            QTimer.singleShot(100, poll)

    QTimer.singleShot(100, poll)
    QTimer.singleShot(int(args.timeout * 1000), lambda: grab(False))
