"""The main window's traffic with the render queue: which faces to ask for, in which order (the
face on screen first, then the player's frames, then what the open tab shows and the next
candidates), where each render goes, and what to say when one fails or the renderer is missing.

The controller lists the keys; this only routes them between the queue and the window's views.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..model.messages import message_for
from ..model.ports import RenderKey, Rendered

if TYPE_CHECKING:
    from .window import MainWindow


class Renders:
    """Asks the queue for the window's renders and hands each one to the views that want it."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.first_done = False  # the large view has painted its first wanted render
        self.service_up = False  # the render service started
        self.rendered = False  # a first render came back (painted or not)
        self.asked = False  # what the head cannot show was asked (once)
        self.reported: set[str] = set()  # each render failure is reported once

    def face_key(self) -> RenderKey:
        """The large face: the player's frame once it plays this sample, else the still (the
        neutral head while Space is held, or until something is generated)."""
        w = self.window
        return w.playback.face_key() or w.controller.shown_key()

    def request(self) -> None:
        """Ask for what the window shows now, most wanted first."""
        w = self.window
        key = self.face_key()
        if key != w.face.wanted:
            w.face.want(key)
        if w.queue.unavailable is not None:
            # no renderer: said once; the review goes on without pictures
            w.face.set_message("Rendering is unavailable: " + w.queue.unavailable
                               + "\nVerdicts, the FAP table and export still work.")
            return
        keys: list[RenderKey] = []
        tab = w.tabs.currentWidget()
        if tab is w.grid:
            keys.extend(w.grid.keys())
        elif tab is w.editor:
            keys.extend(w.editor.keys())
        else:
            keys.extend(w.review.context_keys())
        keys.extend(w.controller.main_keys())
        if tab is w.review:
            keys[1:1] = w.playback.keys()  # after the face on screen, before the rest
        w.queue.want(keys, self.offer, self.failed)

    def offer(self, key: RenderKey, rendered: Rendered) -> None:
        w = self.window
        for view in (w.face, w.grid, w.review, w.editor, w.playback):
            view.offer(key, rendered.image)
        if not self.rendered:
            self.rendered = True
            if not w.face.isVisible():  # another tab is open: no first paint will come to ask
                self.ask_cannot_show()

    def painted(self, _key: RenderKey) -> None:
        if not self.first_done:
            self.first_done = True
            self.window.firstRender.emit()
            self.ask_cannot_show()

    def failed(self, key: RenderKey, err: BaseException) -> None:
        w = self.window
        text = message_for(err)
        if key == w.face.wanted:
            w.face.set_message(f"This face could not be rendered:\n{text}")
        if text not in self.reported:
            self.reported.add(text)
            w.errors.report(err, "Rendering failed")

    def started(self, error: BaseException | None) -> None:
        w = self.window
        if error is not None:
            self.request()  # says that rendering is unavailable, and why
            w.errors.report(error, "No renderer")
            return
        self.service_up = True
        self.ask_cannot_show()
        w.status.showMessage("Renderer ready", 3000)

    def ask_cannot_show(self) -> None:
        """What the head cannot show, once the service is up and the first face painted (or, when
        the large face is hidden behind another tab, rendered): asking builds the head's rig on
        this thread, which the first render needs first."""
        w = self.window
        ready = self.first_done or (self.rendered and not w.face.isVisible())
        if self.service_up and ready and not self.asked and w.render is not None:
            self.asked = True
            with w.errors.reporting():
                w.controller.set_cannot_show(w.render.cannot_show())
