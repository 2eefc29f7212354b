"""A render on screen: a QImage drawn scaled into a plain widget (never a GL widget), with a marker
and the list of the FAPs the head drew other than asked, when there are any.

A Qt GL context on the GUI thread would clash with the render service's EGL context (an EGL
context belongs to the thread that made it, and the render service keeps its own on its render
thread), so renders arrive as images and are painted here. The widget remembers which render key
it shows, and says when a wanted picture was first painted (the window's first render).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from PySide6.QtCore import QPoint, QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QFont, QImage, QMouseEvent, QPainter, QPaintEvent, QPen
from PySide6.QtWidgets import QSizePolicy, QWidget

from ..model.ports import RenderKey

#: The marker's colour: the face on screen is not quite the values it is judged by.
REDUCED_COLOUR = QColor("#f59f00")
#: Lines of the reduced FAPs' list painted over a face this tall or taller (smaller faces, as in
#: the compare grid, show the marker and keep the list in their tooltip).
LIST_FROM = 300
LIST_LINES = 6


class FaceView(QWidget):
    clicked = Signal()
    painted = Signal(object)  # a RenderKey, the first time its picture was painted

    def __init__(self, parent: QWidget | None = None, minimum: int = 96) -> None:
        super().__init__(parent)
        self.image: QImage | None = None
        self.key: RenderKey | None = None
        self.wanted: RenderKey | None = None
        self.placeholder = "No render yet"
        self.border: QColor | None = None
        self._painted_key: RenderKey | None = None
        #: Dim the old picture while a new one is on its way (off where the old face must stay
        #: as it was until the new one is ready, as in the correction editor).
        self.dim_while_waiting = True
        #: What the head drew other than asked for a key's values, one line per FAP (the window
        #: gives the model's Drawings); ``reduced``: that list for the picture shown.
        self.reductions_of: Callable[[RenderKey], Sequence[str]] | None = None
        self.reduced: tuple[str, ...] = ()
        self._tip = ""
        self.setMinimumSize(minimum, minimum)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)

    def sizeHint(self) -> QSize:
        return QSize(512, 512)

    # -- display-only setters ------------------------------------------------------------------

    def want(self, key: RenderKey | None, placeholder: str = "Rendering...") -> None:
        """What this view should show; until it arrives the old picture stays, dimmed."""
        self.wanted = key
        if key is None:
            self.image, self.key = None, None
        self.placeholder = placeholder
        self.update()

    def offer(self, key: RenderKey, image: QImage) -> bool:
        """Show ``image`` if it is the wanted one; False (dropped) if it is stale."""
        if key != self.wanted:
            return False
        self.image, self.key = image, key
        self.refresh_reductions()
        self.update()
        return True

    def refresh_reductions(self) -> None:
        """Ask again what the head drew for the picture shown (its drawing became known)."""
        reduced = tuple(self.reductions_of(self.key)) if self.key is not None and \
            self.reductions_of is not None else ()
        if reduced != self.reduced:
            self.reduced = reduced
            self._show_tip()
            self.update()

    def setToolTip(self, text: str) -> None:
        """The owner's tooltip, with the reduced FAPs' list under it."""
        self._tip = text
        self._show_tip()

    def _show_tip(self) -> None:
        listed = "\n".join(self.reduced)
        extra = f"Drawn other than asked by this head:\n{listed}" if listed else ""
        super().setToolTip("\n\n".join(t for t in (self._tip, extra) if t))

    @property
    def marker(self) -> str:
        """The marker's words ("" when the face draws every FAP as asked)."""
        n = len(self.reduced)
        return "" if not n else f"\u26a0 {n} FAP{'s' if n > 1 else ''} drawn other than asked"

    def set_message(self, text: str) -> None:
        self.placeholder = text
        self.update()

    def set_border(self, colour: QColor | None) -> None:
        self.border = colour
        self.update()

    @property
    def showing_wanted(self) -> bool:
        return self.wanted is not None and self.key == self.wanted

    # -- events --------------------------------------------------------------------------------

    def mousePressEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self.clicked.emit()
        super().mousePressEvent(event)

    def paintEvent(self, event: QPaintEvent) -> None:
        p = QPainter(self)
        p.fillRect(self.rect(), QColor("#202124"))
        if self.image is not None and not self.image.isNull():
            side = min(self.width(), self.height())
            iw, ih = self.image.width(), self.image.height()
            scale = min(self.width() / iw, self.height() / ih)
            w, h = iw * scale, ih * scale
            target = QRectF((self.width() - w) / 2, (self.height() - h) / 2, w, h)
            p.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform, side < max(iw, ih))
            p.drawImage(target, self.image)
            if not self.showing_wanted and self.dim_while_waiting:
                p.fillRect(self.rect(), QColor(32, 33, 36, 110))
            elif self._painted_key != self.key:
                self._painted_key = self.key
                self.painted.emit(self.key)
        if self.image is not None and self.reduced:
            self._paint_marker(p)
        if not self.showing_wanted and (self.dim_while_waiting or self.image is None):
            p.setPen(QColor("#e8eaed"))
            p.drawText(self.rect().adjusted(8, 8, -8, -8),
                       Qt.AlignmentFlag.AlignCenter | Qt.TextFlag.TextWordWrap, self.placeholder)
        if self.border is not None:
            p.setPen(QPen(self.border, 4))
            p.drawRect(self.rect().adjusted(2, 2, -2, -2))
        p.end()

    def _paint_marker(self, p: QPainter) -> None:
        """The marker at the top left (the count, or just the sign where the face is small) and,
        on a large face, the list of reduced FAPs along its bottom."""
        font = QFont(p.font())
        font.setPointSizeF(max(7.0, font.pointSizeF() * (0.9 if self.height() < LIST_FROM else 1.0)))
        p.setFont(font)
        text = self.marker if self.width() >= 200 else "\u26a0"
        box = p.fontMetrics().boundingRect(text).adjusted(-6, -3, 6, 3)
        box.moveTopLeft(QPoint(8, 8))
        p.fillRect(box, REDUCED_COLOUR)
        p.setPen(QColor("#202124"))
        p.drawText(box, Qt.AlignmentFlag.AlignCenter, text)
        if self.height() < LIST_FROM:
            return
        lines = list(self.reduced[:LIST_LINES])
        if len(self.reduced) > LIST_LINES:
            lines.append(f"... and {len(self.reduced) - LIST_LINES} more (tooltip)")
        step = p.fontMetrics().height()
        strip = self.rect().adjusted(0, self.height() - step * len(lines) - 10, 0, 0)
        p.fillRect(strip, QColor(32, 33, 36, 190))
        p.setPen(REDUCED_COLOUR)
        p.drawText(strip.adjusted(8, 5, -8, -5), Qt.AlignmentFlag.AlignLeft, "\n".join(lines))
