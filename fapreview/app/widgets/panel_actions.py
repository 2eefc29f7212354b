"""The main window's panel actions, kept apart from the window: View > Lead view (no peeking
otherwise; a lead's only, asked first and recorded: :mod:`fapreview.app.model.lead_view`),
Study > Take a study (the full-screen study mode over this window's database) and the Results
tab. The window delegates these actions here and gives the collaborators they need."""

from __future__ import annotations

from typing import Any

from PySide6.QtGui import QAction
from PySide6.QtWidgets import QInputDialog, QMessageBox, QStatusBar, QTabWidget, QWidget

from ...core.errors import FapreviewError
from ..model.controller import ReviewController
from ..model.ports import RenderPort
from ..model.results_view import study_label
from ..model.study_ports import StudyPort
from ..model.study_session import StudySession
from .errors import ErrorChannel
from .question import ask
from .results_tab import ResultsTab
from .study_mode import StudyWindow


class PanelActions:
    """The lead view, the study mode and the Results tab of one review window (``host``: the
    window the study mode stands in for while it is open)."""

    def __init__(self, controller: ReviewController, render: RenderPort | None,
                 errors: ErrorChannel, host: QWidget, status: QStatusBar,
                 tabs: QTabWidget) -> None:
        self.controller = controller
        self.render = render
        self.errors = errors
        self.host = host
        self.status = status
        self.tabs = tabs
        self.results = ResultsTab(self.studies, errors)
        self.results.setObjectName("resultsTab")
        tabs.addTab(self.results, "Results")
        self.study: StudyWindow | None = None
        #: The window's View > Lead view action (checkable), once the window has made it.
        self.lead_action: QAction | None = None
        #: The latest "show the lead view?" question (None: none was asked).
        self.question: QMessageBox | None = None

    def actions_made(self, lead_action: QAction) -> None:
        """Once the window's actions exist: the lead view is a setting, on or off."""
        self.lead_action = lead_action
        lead_action.setCheckable(True)

    def studies(self) -> StudyPort | None:
        """The open database's studies (None without one)."""
        store = self.controller.store
        return None if store is None else store.studies()

    def toggle_lead_view(self, on: Any = None) -> None:
        """View > Lead view: every status and verdict (a lead's only, after a question, and
        recorded), or (off, at once) only of what this reviewer has judged. ``on`` None flips
        it. A reviewer who is not a lead is told why not, and sees nothing more."""
        c = self.controller
        on = (not c.statuses.lead_view) if on is None else bool(on)
        if not on or c.statuses.lead_view:
            c.set_lead_view(on)
            self._shown()
            return
        why = c.reading.lead_refusal()
        self._shown()  # off until the lead says yes
        if why is not None:
            raise FapreviewError(why)
        self.question = ask(self.host, "Lead view",
                            "Show every status, verdict and comment, also of the faces you "
                            f"({c.reviewer}) have not judged yet? While it is on, your own "
                            "judgements are no longer blind. Turning it on is recorded in the "
                            "review, under your name and with the time.", "leadViewQuestion",
                            lambda: c.set_lead_view(True), self.errors, then=self._shown)

    def _shown(self) -> None:
        """The action's check mark and the status bar say what the window shows now."""
        on = self.controller.statuses.lead_view
        self.reader_changed()
        if self.lead_action is not None:
            self.lead_action.setChecked(on)
        self.status.showMessage("lead view: every status shown (recorded)" if on else
                                "statuses hidden until you judge them", 4000)

    def reader_changed(self) -> None:
        """Another reviewer, or the lead view on or off: results read for the reader before are
        not left on screen (the tab reads them again, as the new reader, when asked)."""
        if self.tabs.currentWidget() is self.results:
            self.results.refresh()
        else:
            self.results.clear("Study > Results (Ctrl+Shift+U) reads a study's results as you "
                               "may see them.")

    def show_results(self, *_: Any) -> None:
        self.tabs.setCurrentWidget(self.results)
        self.results.refresh()

    def take_study(self, study_id: Any = None) -> StudyWindow | None:
        """Study > Take a study: the study mode, full screen, in place of this window until it
        closes. Without ``study_id`` the reviewer picks one of the database's studies."""
        port = self.studies()
        reviewer = self.controller.reviewer
        if port is None or reviewer is None:
            raise FapreviewError("a study needs a database and a reviewer (File > Reviewer...)")
        if not isinstance(study_id, int) or isinstance(study_id, bool):
            study_id = self._choose(port)
            if study_id is None:
                return None
        session = StudySession(port, study_id, reviewer)
        self.study = StudyWindow(session, self.render, self.errors)
        self.study.closed.connect(self._back)
        self.host.hide()  # nothing of the review (words, traces, the FAP table) beside the faces
        self.study.showFullScreen()
        self.study.activateWindow()
        return self.study

    def _choose(self, port: StudyPort) -> int | None:
        items = port.studies()
        if not items:
            raise FapreviewError("this database holds no study yet: the lead makes one with "
                                 "`fapreview study create`")
        labels = [study_label(i) for i in items]
        text, ok = QInputDialog.getItem(self.host, "Take a study", "Study:", labels, 0, False)
        return items[labels.index(text)].id if ok and text in labels else None

    def _back(self) -> None:
        self.study = None
        self.host.show()
        self.controller.reload()
