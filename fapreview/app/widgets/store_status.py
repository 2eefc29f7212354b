"""The window's side of its review store: opening a file or a server (a server in a background
thread, the window saying "connecting to ..." meanwhile and staying usable), the status bar's
line while the store is out of reach, and what the controller has to say once (the store went
away, came back, refused a kept verdict).

Display and wiring only: what to do with a store that goes away is the controller's
(:mod:`fapreview.app.model.syncing`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from PySide6.QtCore import QObject
from PySide6.QtWidgets import QLabel

from ...core.errors import FapreviewError
from ..model.link import in_background
from ..model.ports import StorePort

if TYPE_CHECKING:
    from .window import MainWindow


class StoreStatus(QObject):
    def __init__(self, window: MainWindow, open_store: Callable[[str], StorePort] | None,
                 is_server: Callable[[str], bool] | None) -> None:
        super().__init__(window)
        self.window = window
        self.open_store = open_store
        self.is_server = is_server
        #: The server being connected to, while it is (shown in the title and the status bar).
        self.connecting: str | None = None
        self._close_warned = False
        self.label = QLabel("")
        self.label.setObjectName("connection")
        window.statusBar().addPermanentWidget(self.label)

    def open(self, target: str) -> None:
        """Open ``target``: a file at once (a foreign or locked file raises here, the open one
        stays); a server in the background, while the window goes on with the open one."""
        if self.open_store is None:
            return
        if self.is_server is not None and self.is_server(target):
            self.connecting = target
            self.show()
            opener = self.open_store
            in_background(lambda: opener(target), self.window.poster.post,
                          lambda outcome: self._opened(target, outcome))
            return
        self._use_or_close(self.open_store(target))

    def _opened(self, target: str, outcome: object) -> None:
        if self.connecting == target:
            self.connecting = None
        self.show()
        if isinstance(outcome, BaseException):
            self.window.errors.report(outcome, "Cannot open the database")
            return
        with self.window.errors.reporting("Cannot open the database"):
            self._use_or_close(outcome)  # type: ignore[arg-type]

    def _use_or_close(self, store: StorePort) -> None:
        try:
            self.use(store)
        except BaseException:
            if self.window.controller.store is not store:
                store.close()  # refused (acts still kept for the open one): not ours to keep
            raise

    def use(self, store: StorePort) -> None:
        """Review ``store`` from now on; on a server, as its role unless a reviewer is chosen."""
        w = self.window
        w.controller.set_store(store)  # the review and the render cache move; the old one closes
        if w.controller.reviewer is None and store.role:
            w.set_reviewer(store.role)
        w.update_title()
        self.show()
        w.status.showMessage(f"opened {store.location}", 4000)

    def tick(self) -> None:
        """The sync timer: take in others' changes (or probe a store out of reach), then say
        what there is to say."""
        try:
            if self.window.controller.tick():
                self.window.status.showMessage("updated with what others stored", 4000)
        except FapreviewError as err:  # a busy database now is no reason for a dialog per tick
            self.window.status.showMessage(f"could not look for others' changes: {err}", 4000)
        self.show()

    def may_close(self) -> bool:
        """Whether the window may close now: not while verdicts kept for a store out of reach
        wait, unless the reviewer closes it a second time after being told."""
        kept = len(self.window.controller.outbox)
        if not kept or self._close_warned:
            return True
        self._close_warned = True
        self.window.errors.report(
            f"{kept} verdict(s) have not reached the review store yet (it is out of reach); "
            "they are sent when it is back. Close again to quit without them.", "Not sent yet")
        return False

    def show(self) -> None:
        """The connection line, and the controller's notices (once each)."""
        c = self.window.controller
        text = f"connecting to {self.connecting}..." if self.connecting else c.connection_text()
        self.label.setText(text or "")
        self.label.setStyleSheet("color: #c92a2a;" if text and not self.connecting else "")
        for kind, notice in c.take_notices():
            if kind == "warning":
                self.window.errors.report(notice, "The review store")
            else:
                self.window.status.showMessage(notice, 6000)
        self.window.update_title()
