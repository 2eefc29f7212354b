"""The Review tab: the header, the large face (with, on K, the neutral face and the two parent
profiles beside it, the paper's Fig. 3 layout: neutral | fear | depressed | sadness), the view
controls, the player, the comment and the verdict buttons.

Display only: the window fills it from the controller and connects its controls.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QImage
from PySide6.QtWidgets import (QButtonGroup, QCheckBox, QHBoxLayout, QLabel, QLayout, QLineEdit,
                               QPushButton, QRadioButton, QSizePolicy, QVBoxLayout, QWidget)

from ..model.context import ContextFace
from ..model.ports import RenderKey
from .face_view import FaceView

#: The review tab's buttons: (action name, label); the names are the window's methods.
REVIEW_BUTTONS = (("previous", "< Prev"), ("approve", "Approve (A)"), ("reject", "Reject (R)"),
                  ("skip", "Skip (S)"), ("undo", "Undo"), ("next", "Next >"))


class Captioned(QWidget):
    """A face with a caption under it."""

    def __init__(self, face: FaceView, caption: str = "", parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.face = face
        self.caption = QLabel(caption)
        self.caption.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.caption.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(face, 1)
        layout.addWidget(self.caption)


class ReviewTab(QWidget):
    action = Signal(str)  # a button's action name

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.header = QLabel("")
        self.header.setObjectName("reviewHeader")
        self.header.setWordWrap(True)
        self.header.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.face = FaceView(minimum=256)
        self.face.setObjectName("face")
        self.face.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.comment = QLineEdit()
        self.comment.setObjectName("comment")
        self.comment.setPlaceholderText("Comment on this sample, stored with its verdict (C)")
        self.comment.returnPressed.connect(self.face.setFocus)
        self.layout_ = QVBoxLayout(self)
        self.layout_.addWidget(self.header)
        self.layout_.addLayout(self._build_faces(), 1)
        self.layout_.addLayout(self._build_view_controls())
        self.layout_.addWidget(self.comment)
        self.layout_.addLayout(self._build_buttons())

    def _build_faces(self) -> QLayout:
        """The large face, and the context faces around it (hidden until K)."""
        self.context = [Captioned(FaceView(minimum=64)) for _ in range(3)]
        for i, c in enumerate(self.context):
            c.setObjectName(f"context{i}")
            c.hide()
        self.main = Captioned(self.face)
        row = QHBoxLayout()
        for w in (self.context[0], self.context[1], self.main, self.context[2]):
            row.addWidget(w, 1)
        return row

    def _build_view_controls(self) -> QLayout:
        self.view_front = QRadioButton("front")
        self.view_three = QRadioButton("three-quarter")
        self.view_group = QButtonGroup(self)
        for i, b in enumerate((self.view_front, self.view_three)):
            self.view_group.addButton(b, i)
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.view_front.setChecked(True)
        self.heat = QCheckBox("heat map")
        self.heat.setObjectName("heatmap")
        self.heat.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.context_box = QCheckBox("context (K)")
        self.context_box.setObjectName("contextToggle")
        self.context_box.setToolTip("The neutral face and the two parent profiles beside the "
                                    "candidate (the paper's Fig. 3)")
        self.context_box.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.xface = QCheckBox("as Xface (X)")
        self.xface.setObjectName("asXface")
        self.xface.setToolTip("Draw the faces as Xface shows them: it fills an inner or outer lip "
                              "FAP that is 0 from its partner (the xface export writes both)")
        self.xface.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        controls = QHBoxLayout()
        view = QLabel("View:")
        view.setToolTip("Hold Space to see the neutral face instead")  # also in Help (F1)
        self.face.setToolTip("Hold Space: the neutral face")
        for widget in (view, self.view_front, self.view_three, self.heat, self.context_box,
                       self.xface):
            controls.addWidget(widget)
        controls.addStretch(1)
        return controls

    def _build_buttons(self) -> QLayout:
        buttons = QHBoxLayout()
        for name, text in REVIEW_BUTTONS:
            b = QPushButton(text)
            b.setObjectName(f"button_{name}")
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            b.clicked.connect(lambda _c=False, n=name: self.action.emit(n))
            buttons.addWidget(b)
        return buttons

    def add_player(self, bar: QWidget) -> None:
        """The player's bar, under the view controls."""
        self.layout_.insertWidget(3, bar)

    # -- context ------------------------------------------------------------------------------

    @property
    def context_on(self) -> bool:
        return self.context_box.isChecked()

    def show_context(self, faces: list[ContextFace] | None) -> None:
        """Show these faces beside the candidate (neutral, parents), or hide them (None)."""
        self.main.caption.setText("candidate" if faces else "")
        side = 128 if faces else 256  # four faces fit the centre pane
        self.face.setMinimumSize(side, side)
        for i, view in enumerate(self.context):
            face = faces[i] if faces and i < len(faces) else None
            view.setVisible(face is not None)
            if face is not None:
                view.caption.setText(face.caption)
                view.face.want(face.key, "Rendering..." if face.key else face.caption)

    def context_keys(self) -> list[RenderKey]:
        return [v.face.wanted for v in self.context if v.isVisible() and v.face.wanted]

    def offer(self, key: RenderKey, image: QImage) -> None:
        for view in self.context:
            view.face.offer(key, image)
