"""Every reduction in sight: the window's faces (the review's, the compare grid's, the editor's)
and its FAP table learn what the head drew for the values they show, and a request the head must
reduce is confirmed before it is stored.

The model's :class:`~fapreview.app.model.drawn_faces.Drawings` knows what the head draws; this
module only connects it to the render port (renders bring their drawing along, faces from the PNG
cache are asked for off the GUI thread) and to the views, and asks the expert.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

from PySide6.QtWidgets import QMessageBox

from ..model.drawn_faces import Values, pairs
from ..model.ports import RenderKey
from .face_view import FaceView

if TYPE_CHECKING:
    from .window import MainWindow


def wire(window: MainWindow) -> None:
    """Give the controller's drawings the render port, and every face of the window the list of
    its reduced FAPs; what becomes known is shown at once (the table, the faces)."""
    c = window.controller
    drawings = c.drawings
    if window.render_port is not None:
        drawings.ask = window.render_port.drawing
    drawings.post = window.poster.post

    def lines(key: RenderKey) -> tuple[str, ...]:
        return drawings.lines_of(key.values)

    for face in faces(window):
        face.reductions_of = lines
    window.grid.set_reductions_source(lines)

    def learned(values: Values) -> None:
        target = c.cursor.current
        if target is not None and c.current_candidate is not None and \
                pairs(c.plan.shown_values(target)) == values:
            window.table.set_rows(c.fap_rows())
        for face in faces(window):
            face.refresh_reductions()
        window.editor.show_reductions()

    drawings.subscribe(learned)


def faces(window: MainWindow) -> Iterable[FaceView]:
    """Every face of the window (the grid's cells are made again when its shape changes)."""
    return window.findChildren(FaceView)


def ask_first(window: MainWindow, then: Callable[[], None],
              what: str = "this request") -> Callable[[str], bool]:
    """A ``confirm`` for the controller: it says no for now (nothing is stored) and asks the
    expert in a window-modal box naming the FAPs the head must reduce; Yes runs ``then`` (the
    same request again, stored without asking). Never a blocking dialog: the review goes on."""

    def confirm(warning: str) -> bool:
        box = QMessageBox(QMessageBox.Icon.Warning, "The head draws less than asked",
                          f"The head will draw some values of {what} less than asked, so the "
                          "faces judged will not be quite what is stored:\n\n" + warning
                          + "\n\nStore it all the same?",
                          QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No, window)
        box.setObjectName("reducedConfirm")
        box.setDefaultButton(QMessageBox.StandardButton.Yes)
        box.accepted.connect(window.errors.guard(then))
        window.dialogs["reduced"] = box
        box.open()
        return False

    return confirm
