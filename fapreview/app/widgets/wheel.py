"""Whissell's activation-evaluation wheel as a clickable picture.

Evaluation runs left to right, activation bottom to top (the wheel angle is atan2(a, e), counted
counter-clockwise from positive evaluation). The archetypes' anchors and the lexicon's words are
plotted; a click picks a point, and the two archetypes whose arc holds it (chosen by the core, given
to :meth:`WheelWidget.set_point`) are drawn highlighted with their arc. Labels are placed by
:mod:`fapreview.app.model.label_layout`, so that no two overlap where words crowd. Display only:
the widget emits the point and shows what it is told.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, QRectF, QSize, Qt, Signal
from PySide6.QtGui import (QColor, QFont, QFontMetricsF, QMouseEvent, QPainter, QPainterPath,
                           QPaintEvent, QPen)
from PySide6.QtWidgets import QSizePolicy, QWidget

from ...core import wheel
from ...core.errors import FapreviewError
from ..model.label_layout import Box, place_labels
from ..model.request_choices import WheelPoint

RADIUS = 3.5  # wheel units from the centre to the rim (Whissell's scale is about -3..+3)


class WheelWidget(QWidget):
    pointPicked = Signal(float, float)  # (activation, evaluation)

    def __init__(self, points: list[WheelPoint], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.points = points
        self.point: tuple[float, float] | None = None
        self.pair: tuple[str, str] | None = None
        self.selected_term: str | None = None
        self.setMinimumSize(200, 200)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setToolTip("Click to pick a point (activation, evaluation); the two archetypes whose "
                        "arc holds it are highlighted")
        self.setCursor(Qt.CursorShape.CrossCursor)

    def sizeHint(self) -> QSize:
        return QSize(260, 260)

    def hasHeightForWidth(self) -> bool:
        return True

    def heightForWidth(self, width: int) -> int:
        return width

    # -- display-only setters ------------------------------------------------------------------

    def set_point(self, point: tuple[float, float] | None, pair: tuple[str, str] | None,
                  term: str | None = None) -> None:
        self.point, self.pair, self.selected_term = point, pair, term
        self.update()

    # -- geometry ------------------------------------------------------------------------------

    def _frame(self) -> tuple[QPointF, float]:
        side = min(self.width(), self.height()) - 24
        return QPointF(self.width() / 2, self.height() / 2), max(side / 2, 10.0)

    def to_screen(self, activation: float, evaluation: float) -> QPointF:
        c, r = self._frame()
        return QPointF(c.x() + evaluation / RADIUS * r, c.y() - activation / RADIUS * r)

    def from_screen(self, x: float, y: float) -> tuple[float, float]:
        c, r = self._frame()
        return (-(y - c.y()) / r * RADIUS, (x - c.x()) / r * RADIUS)

    # -- events --------------------------------------------------------------------------------

    def mousePressEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            a, e = self.from_screen(event.position().x(), event.position().y())
            if math.hypot(a, e) <= RADIUS:
                self.pointPicked.emit(round(a, 2), round(e, 2))
        super().mousePressEvent(event)

    def paintEvent(self, event: QPaintEvent) -> None:
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        c, r = self._frame()
        pal = self.palette()
        p.setPen(QPen(pal.mid().color(), 1))
        p.setBrush(pal.base())
        p.drawEllipse(c, r, r)
        p.drawLine(QPointF(c.x() - r, c.y()), QPointF(c.x() + r, c.y()))
        p.drawLine(QPointF(c.x(), c.y() - r), QPointF(c.x(), c.y() + r))
        small = self._small_font()
        p.setFont(small)
        p.setPen(pal.mid().color())
        p.drawText(QRectF(c.x() + r - 60, c.y() + 2, 58, 14), Qt.AlignmentFlag.AlignRight,
                   "evaluation")
        p.drawText(QRectF(c.x() + 4, c.y() - r, 80, 14), Qt.AlignmentFlag.AlignLeft, "activation")
        pair = set(self.pair or ())
        anchors = {pt.archetype: pt for pt in self.points if pt.archetype}
        if self.pair and all(a in anchors for a in self.pair):
            self._draw_arc(p, c, r, anchors[self.pair[0]], anchors[self.pair[1]])
        for pt, (text, font, box, far) in zip(self.points, self._labels(), strict=True):
            s = self.to_screen(pt.activation, pt.evaluation)
            hot = pt.archetype in pair if pt.archetype else pt.term == self.selected_term
            colour = (QColor("#d9480f") if hot else pal.text().color()) if pt.archetype \
                else QColor("#1971c2")
            p.setPen(QPen(colour, 2 if pt.archetype else 1.5))
            p.setBrush(Qt.BrushStyle.NoBrush if pt.provisional else colour)
            p.drawEllipse(s, self._radius(pt), self._radius(pt))
            if far:  # moved away from a crowd: a line says whose label it is
                p.setPen(QPen(pal.mid().color(), 0.8))
                p.drawLine(s, box.center())
            p.setFont(font)
            p.setPen(QPen(colour if pt.archetype or hot else pal.mid().color().darker(130), 1))
            p.drawText(box, Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter, text)
        if self.point is not None:
            s = self.to_screen(*self.point)
            p.setPen(QPen(QColor("#2b8a3e"), 2.5))
            p.drawLine(QPointF(s.x() - 7, s.y()), QPointF(s.x() + 7, s.y()))
            p.drawLine(QPointF(s.x(), s.y() - 7), QPointF(s.x(), s.y() + 7))
        p.end()

    def _radius(self, pt: WheelPoint) -> float:
        return (6.0 if pt.archetype in set(self.pair or ()) else 4.5) if pt.archetype else 3.0

    def _small_font(self) -> QFont:
        small = QFont(self.font())
        small.setPointSizeF(max(self.font().pointSizeF() - 1.5, 6.0))
        return small

    def _labels(self) -> list[tuple[str, QFont, QRectF, bool]]:
        """Each point's label: its text, font, where it goes and whether a line leads to it;
        archetypes are placed first, then the chosen word, then the others."""
        small = self._small_font()
        bold = QFont(small)
        bold.setBold(True)
        texts, fonts = [], []
        for pt in self.points:
            texts.append(pt.archetype or pt.term + (" *" if pt.provisional else ""))
            fonts.append(bold if pt.archetype or pt.term == self.selected_term else small)
        order = sorted(range(len(self.points)), key=lambda i: (
            not self.points[i].archetype, self.points[i].term != self.selected_term))
        sizes, dots = [], []
        for i in order:
            metrics = QFontMetricsF(fonts[i])
            sizes.append((metrics.horizontalAdvance(texts[i]) + 2, metrics.height()))
            s = self.to_screen(self.points[i].activation, self.points[i].evaluation)
            dots.append((s.x(), s.y(), self._radius(self.points[i]) + 1))
        placed = place_labels(sizes, dots, Box(0, 0, self.width(), self.height()))
        out: list[tuple[str, QFont, QRectF, bool] | None] = [None] * len(self.points)
        for k, i in enumerate(order):
            x, y, rad = dots[k]
            box, far = placed[k] or (Box(x + rad + 3, y - sizes[k][1] / 2, *sizes[k]), False)
            out[i] = (texts[i], fonts[i], QRectF(box.x, box.y, box.w, box.h), far)
        return out  # type: ignore[return-value]

    def label_rects(self) -> list[QRectF]:
        """Where each point's label is drawn (in the order of :attr:`points`)."""
        return [rect for _, _, rect, _ in self._labels()]

    def _draw_arc(self, p: QPainter, c: QPointF, r: float, a1: WheelPoint, a2: WheelPoint) -> None:
        """The arc between the two archetypes on the rim: the core's own arc, so that what is
        drawn is what the rules weigh along (Qt's angles also run counter-clockwise from +x)."""
        try:
            arc = wheel.arc_between(wheel.angle(a1.activation, a1.evaluation),
                                    wheel.angle(a2.activation, a2.evaluation))
        except FapreviewError:  # opposite archetypes: no shorter arc to draw
            return
        path = QPainterPath()
        rect = QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r)
        path.arcMoveTo(rect, arc.start)
        path.arcTo(rect, arc.start, arc.span)
        p.setPen(QPen(QColor(217, 72, 15, 150), 6))
        p.setBrush(Qt.BrushStyle.NoBrush)
        p.drawPath(path)
