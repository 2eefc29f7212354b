"""The main window's panel actions, kept apart from the window: View > Lead view (no peeking
otherwise), Study > Take a study (the full-screen study mode over this window's database) and the
Results tab. The window delegates these actions here."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from PySide6.QtGui import QAction
from PySide6.QtWidgets import QInputDialog

from ...core.errors import FapreviewError
from ..model.results_view import study_label
from ..model.study_ports import StudyPort
from ..model.study_session import StudySession
from .results_tab import ResultsTab
from .study_mode import StudyWindow

if TYPE_CHECKING:
    from .window import MainWindow


class PanelActions:
    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.results = ResultsTab(self.studies, window.errors)
        self.results.setObjectName("resultsTab")
        self.study: StudyWindow | None = None

    def actions_made(self) -> None:
        """Once the window's actions exist: the lead view is a setting, on or off."""
        self.window.findChild(QAction, "action_toggle_lead_view").setCheckable(True)

    def studies(self) -> StudyPort | None:
        """The open database's studies (None without one)."""
        store = self.window.controller.store
        return None if store is None else store.studies(self.window.controller.reviewer)

    def toggle_lead_view(self, on: Any = None) -> None:
        """View > Lead view: every status and verdict, or (off) only of what this reviewer has
        judged. ``on`` None flips it."""
        w = self.window
        action = w.findChild(QAction, "action_toggle_lead_view")
        on = (not w.controller.lead_view) if on is None else bool(on)
        action.setChecked(on)
        w.controller.set_lead_view(on)
        w.status.showMessage("lead view: every status shown" if on else
                             "statuses hidden until you judge them", 4000)

    def show_results(self, *_: Any) -> None:
        self.window.tabs.setCurrentWidget(self.results)
        self.results.refresh()

    def take_study(self, study_id: Any = None) -> StudyWindow | None:
        """Study > Take a study: the study mode, full screen, in place of this window until it
        closes. Without ``study_id`` the reviewer picks one of the database's studies."""
        w = self.window
        port = self.studies()
        if port is None or w.controller.reviewer is None:
            raise FapreviewError("a study needs a database and a reviewer (File > Reviewer...)")
        if not isinstance(study_id, int) or isinstance(study_id, bool):
            study_id = self._choose(port)
            if study_id is None:
                return None
        session = StudySession(port, study_id, w.controller.reviewer)
        self.study = StudyWindow(session, w.render, w.errors)
        self.study.closed.connect(self._back)
        w.hide()  # nothing of the review (words, traces, the FAP table) beside the faces
        self.study.showFullScreen()
        self.study.activateWindow()
        return self.study

    def _choose(self, port: StudyPort) -> int | None:
        items = port.studies()
        if not items:
            raise FapreviewError("this database holds no study yet: the lead makes one with "
                                 "`fapreview study create`")
        labels = [study_label(i) for i in items]
        text, ok = QInputDialog.getItem(self.window, "Take a study", "Study:", labels, 0, False)
        return items[labels.index(text)].id if ok and text in labels else None

    def _back(self) -> None:
        self.study = None
        self.window.show()
        self.window.controller.reload()
