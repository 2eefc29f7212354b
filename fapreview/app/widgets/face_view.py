"""A render on screen: a QImage drawn scaled into a plain widget (never a GL widget).

A Qt GL context on the GUI thread would clash with the render service's EGL context (an EGL
context belongs to the thread that made it, and the render service keeps its own on its render
thread), so renders arrive as images and are painted here. The widget remembers which render key
it shows, and says when a wanted picture was first painted (the window's first render).
"""

from __future__ import annotations

from PySide6.QtCore import QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QImage, QMouseEvent, QPainter, QPaintEvent, QPen
from PySide6.QtWidgets import QSizePolicy, QWidget

from ..model.ports import RenderKey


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
        self.update()
        return True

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
            if not self.showing_wanted:
                p.fillRect(self.rect(), QColor(32, 33, 36, 110))
            elif self._painted_key != self.key:
                self._painted_key = self.key
                self.painted.emit(self.key)
        if not self.showing_wanted:
            p.setPen(QColor("#e8eaed"))
            p.drawText(self.rect().adjusted(8, 8, -8, -8),
                       Qt.AlignmentFlag.AlignCenter | Qt.TextFlag.TextWordWrap, self.placeholder)
        if self.border is not None:
            p.setPen(QPen(self.border, 4))
            p.drawRect(self.rect().adjusted(2, 2, -2, -2))
        p.end()
