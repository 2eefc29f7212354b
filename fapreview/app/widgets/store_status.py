"""The window's side of its review store: opening a file or a server (a server in a background
thread, the window saying "connecting to ..." meanwhile and staying usable), the status bar's
line while the store is out of reach, and what the controller has to say once (the store went
away, came back, refused a kept verdict).

Display and wiring only: what to do with a store that goes away is the controller's store
session (:mod:`fapreview.app.model.store_session`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import cast

from PySide6.QtCore import QObject
from PySide6.QtWidgets import QLabel, QStatusBar

from ...core.errors import FapreviewError
from ..model.controller import ReviewController
from ..model.link import Post, in_background
from ..model.ports import StorePort
from .errors import ErrorChannel


class StoreStatus(QObject):
    """The store's side of one review window, given what it acts on: the controller, the status
    bar, the error channel, how to bring a background answer to the window's thread (``post``),
    and the window's own reactions to a store that opened (``use_role``: review as the server's
    role; ``retitle``: the window's title)."""

    def __init__(self, controller: ReviewController, status: QStatusBar, errors: ErrorChannel,
                 post: Post, *, use_role: Callable[[str], None], retitle: Callable[[], None],
                 open_store: Callable[[str], StorePort] | None,
                 is_server: Callable[[str], bool] | None, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.controller = controller
        self.status = status
        self.errors = errors
        self.post = post
        self.use_role = use_role
        self.retitle = retitle
        self.open_store = open_store
        self.is_server = is_server
        #: The server being connected to, while it is (shown in the title and the status bar).
        self.connecting: str | None = None
        self._close_warned = False
        self.label = QLabel("")
        self.label.setObjectName("connection")
        status.addPermanentWidget(self.label)

    def open(self, target: str) -> None:
        """Open ``target``: a file at once (a foreign or locked file raises here, the open one
        stays); a server in the background, while the window goes on with the open one."""
        if self.open_store is None:
            return
        if self.is_server is not None and self.is_server(target):
            self.connecting = target
            self.show()
            opener = self.open_store
            in_background(lambda: opener(target), self.post,
                          lambda outcome: self._opened(target, outcome))
            return
        self._use_or_close(self.open_store(target))

    def _opened(self, target: str, outcome: object) -> None:
        if self.connecting == target:
            self.connecting = None
        self.show()
        if isinstance(outcome, BaseException):
            self.errors.report(outcome, "Cannot open the database")
            return
        with self.errors.reporting("Cannot open the database"):
            self._use_or_close(cast(StorePort, outcome))  # what open_store gave

    def _use_or_close(self, store: StorePort) -> None:
        try:
            self.use(store)
        except BaseException:
            if self.controller.store is not store:
                store.close()  # refused (acts still kept for the open one): not ours to keep
            raise

    def use(self, store: StorePort) -> None:
        """Review ``store`` from now on; on a server, as its role unless a reviewer is chosen."""
        c = self.controller
        c.set_store(store)  # the review and the render cache move; the old one closes
        if c.reviewer is None and store.role:
            self.use_role(store.role)
        self.retitle()
        self.show()
        self.status.showMessage(f"opened {store.location}", 4000)

    def tick(self) -> None:
        """The sync timer: take in others' changes (or probe a store out of reach), then say
        what there is to say."""
        try:
            if self.controller.tick():
                self.status.showMessage("updated with what others stored", 4000)
        except FapreviewError as err:  # a busy database now is no reason for a dialog per tick
            self.status.showMessage(f"could not look for others' changes: {err}", 4000)
        self.show()

    def may_close(self) -> bool:
        """Whether the window may close now: not while verdicts kept for a store out of reach
        wait, unless the reviewer closes it a second time after being told."""
        kept = len(self.controller.session.outbox)
        if not kept or self._close_warned:
            return True
        self._close_warned = True
        self.errors.report(
            f"{kept} verdict(s) have not reached the review store yet (it is out of reach); "
            "they are sent when it is back. Close again to quit without them.", "Not sent yet")
        return False

    def show(self) -> None:
        """The connection line, and the controller's notices (once each)."""
        session = self.controller.session
        text = f"connecting to {self.connecting}..." if self.connecting else session.connection_text()
        self.label.setText(text or "")
        self.label.setStyleSheet("color: #c92a2a;" if text and not self.connecting else "")
        for kind, notice in session.take_notices():
            if kind == "warning":
                self.errors.report(notice, "The review store")
            else:
                self.status.showMessage(notice, 6000)
        self.retitle()
