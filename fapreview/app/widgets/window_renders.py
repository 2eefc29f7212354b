"""The main window's traffic with the render queue: which faces to ask for, in which order (the
face on screen first, then the player's frames, then what the open tab shows and the next
candidates), where each render goes, and what to say when one fails or the renderer is missing.

The controller lists the keys; this only routes them between the queue and the views it is given.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from PySide6.QtGui import QImage
from PySide6.QtWidgets import QStatusBar, QWidget

from ..model.controller import ReviewController
from ..model.messages import message_for
from ..model.ports import RenderKey, Rendered, RenderPort
from ..model.render_queue import RenderQueue
from .errors import ErrorChannel
from .face_view import FaceView
from .player import Playback


class TakesRenders(Protocol):
    """A view that shows the renders it wants (the face, the grid, the editor, the player)."""

    def offer(self, key: RenderKey, image: QImage) -> object: ...


@dataclass
class Tabs:
    """The window's tabs as the renders need them: which one is open, and what each shows."""

    current: Callable[[], QWidget | None]
    review: QWidget
    review_keys: Callable[[], list[RenderKey]]
    grid: QWidget
    grid_keys: Callable[[], list[RenderKey]]
    editor: QWidget
    editor_keys: Callable[[], list[RenderKey]]


@dataclass
class Renders:
    """Asks the queue for the window's renders and hands each one to the views that want it."""

    controller: ReviewController
    queue: RenderQueue
    render: RenderPort | None
    face: FaceView
    playback: Playback
    tabs: Tabs
    #: Every view that may want a render, the large face first.
    views: Sequence[TakesRenders]
    errors: ErrorChannel
    status: QStatusBar
    first_render: Callable[[], None]
    first_done: bool = False  # the large view has painted its first wanted render
    service_up: bool = False  # the render service started
    rendered: bool = False  # a first render came back (painted or not)
    asked: bool = False  # what the head cannot show was asked (once)
    reported: set[str] = field(default_factory=set)  # each render failure is reported once

    def face_key(self) -> RenderKey:
        """The large face: the player's frame once it plays this sample, else the still (the
        neutral head while Space is held, or until something is generated)."""
        return self.playback.face_key() or self.controller.plan.shown_key()

    def request(self) -> None:
        """Ask for what the window shows now, most wanted first."""
        key = self.face_key()
        if key != self.face.wanted:
            self.face.want(key)
        if self.queue.unavailable is not None:
            # no renderer: said once; the review goes on without pictures
            self.face.set_message("Rendering is unavailable: " + self.queue.unavailable
                                  + "\nVerdicts, the FAP table and export still work.")
            return
        tab = self.tabs.current()
        keys: list[RenderKey] = []
        if tab is self.tabs.grid:
            keys.extend(self.tabs.grid_keys())
        elif tab is self.tabs.editor:
            keys.extend(self.tabs.editor_keys())
        else:
            keys.extend(self.tabs.review_keys())
        keys.extend(self.controller.plan.main_keys())
        if tab is self.tabs.review:
            keys[1:1] = self.playback.keys()  # after the face on screen, before the rest
        self.queue.want(keys, self.offer, self.failed)

    def offer(self, key: RenderKey, rendered: Rendered) -> None:
        self.controller.drawings.shown(key.values, rendered.drawn)  # before the faces show it
        for view in self.views:
            view.offer(key, rendered.image)
        if not self.rendered:
            self.rendered = True
            if not self.face.isVisible():  # another tab is open: no first paint will come to ask
                self.ask_cannot_show()

    def painted(self, _key: RenderKey) -> None:
        if not self.first_done:
            self.first_done = True
            self.first_render()
            self.ask_cannot_show()

    def failed(self, key: RenderKey, err: BaseException) -> None:
        text = message_for(err)
        if key == self.face.wanted:
            self.face.set_message(f"This face could not be rendered:\n{text}")
        if text not in self.reported:
            self.reported.add(text)
            self.errors.report(err, "Rendering failed")

    def started(self, error: BaseException | None) -> None:
        if error is not None:
            self.request()  # says that rendering is unavailable, and why
            self.errors.report(error, "No renderer")
            return
        self.service_up = True
        self.ask_cannot_show()
        self.status.showMessage("Renderer ready", 3000)

    def ask_cannot_show(self) -> None:
        """What the head cannot show, once the service is up and the first face painted (or, when
        the large face is hidden behind another tab, rendered): asking builds the head's rig on
        this thread, which the first render needs first."""
        ready = self.first_done or (self.rendered and not self.face.isVisible())
        if self.service_up and ready and not self.asked and self.render is not None:
            self.asked = True
            with self.errors.reporting():
                self.controller.set_cannot_show(self.render.cannot_show())
