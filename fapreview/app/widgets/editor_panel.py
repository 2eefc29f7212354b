"""The correction editor (the Correct tab): an expert corrects a candidate, or a profile of the
archetype library, FAP by FAP, and sees the face change while the slider moves.

Display only: what is being corrected, its rows, the message and the render keys come from
:class:`~fapreview.app.model.editor.Editor`; edits go to it and the panel shows what it says. The
face re-renders through the window's render queue (latest request wins, stale renders dropped),
at DRAG_SIZE (128 px) while a handle is held and at full size once it is let go. "Generated <-> corrected":
a flicker toggle (T) and side by side.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QImage
from PySide6.QtWidgets import (QCheckBox, QComboBox, QCompleter, QHBoxLayout, QLabel,
                               QLineEdit, QPushButton, QScrollArea, QSizePolicy, QVBoxLayout,
                               QWidget)

from ...core.errors import FapreviewError
from ...core.review_terms import View
from ..model.correcting import Corrections
from ..model.editor import Editor
from ..model.messages import message_for
from ..model.ports import RenderKey
from .face_view import FaceView
from .fap_edit_row import FapEditRow

#: Render size while a slider handle is held (the full size follows on release).
DRAG_SIZE = 128


class EditorPanel(QWidget):
    keysChanged = Signal()  # the window asks the render queue again
    saved = Signal(str)  # what was stored, in words

    def __init__(self, corrections: Corrections, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.corrections = corrections
        self.editor: Editor | None = None
        self.view: View = "front"
        self.render_size = 512  # not self.size: QWidget.size() is Qt's
        self.still: RenderKey | None = None  # the review's key of the sample (cached already)
        self.dragging = False
        self.rows: dict[int, FapEditRow] = {}
        layout = QVBoxLayout(self)
        layout.addLayout(self._build_source_row())
        faces = QHBoxLayout()
        self.generated = FaceView(minimum=160)
        self.generated.setObjectName("generatedFace")
        self.corrected = FaceView(minimum=160)
        self.corrected.setObjectName("correctedFace")
        for face in (self.generated, self.corrected):  # the old face stays, undimmed, until the
            face.dim_while_waiting = False             # new one is ready
        faces.addWidget(self.generated, 1)
        faces.addWidget(self.corrected, 1)
        layout.addLayout(faces, 3)
        layout.addLayout(self._build_toggles())
        layout.addWidget(self._build_rows(), 2)
        layout.addLayout(self._build_save_row())
        self._show_editor()

    # -- building ------------------------------------------------------------------------------

    def _build_source_row(self) -> QVBoxLayout:
        self.title = QLabel("Nothing to correct yet")
        self.title.setObjectName("editorTitle")
        self.title.setWordWrap(True)
        self.title.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.current_button = QPushButton("Correct the sample on screen (E)")
        self.current_button.clicked.connect(lambda: self._guarded(self.open_current))
        self.profiles = QComboBox()
        self.profiles.setObjectName("libraryProfiles")
        self.profiles.setToolTip("Correct a profile of the archetype library (corrected ones "
                                 "included)")
        open_profile = QPushButton("Correct profile")
        open_profile.setObjectName("openProfile")
        open_profile.clicked.connect(
            lambda: self._guarded(self.open_profile, self.profiles.currentText()))
        row = QHBoxLayout()
        for w in (self.current_button, self.profiles, open_profile):
            w.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            row.addWidget(w)
        row.addStretch(1)
        out = QVBoxLayout()
        out.addWidget(self.title)
        out.addLayout(row)
        return out

    def _build_toggles(self) -> QHBoxLayout:
        self.flicker = QPushButton("Show generated (T)")
        self.flicker.setObjectName("flicker")
        self.flicker.setCheckable(True)
        self.flicker.toggled.connect(self._flicker)
        self.side = QCheckBox("side by side")
        self.side.setObjectName("sideBySide")
        self.side.toggled.connect(self._side_by_side)
        self.difference = QCheckBox("difference map")
        self.difference.setObjectName("differenceMap")
        self.difference.setToolTip("The corrected face coloured by how far each point of its "
                                   "skin is from the generated face's")
        self.difference.toggled.connect(self._difference)
        self.face_caption = QLabel("")
        self.face_caption.setObjectName("faceCaption")
        self.face_caption.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        row = QHBoxLayout()
        for w in (self.flicker, self.side, self.difference):
            w.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            row.addWidget(w)
        row.addWidget(self.face_caption, 1)
        return row

    def _build_rows(self) -> QWidget:
        self.rows_box = QWidget()
        self.rows_layout = QVBoxLayout(self.rows_box)
        self.rows_layout.setContentsMargins(2, 2, 2, 2)
        self.rows_layout.addStretch(1)
        scroll = QScrollArea()
        scroll.setWidgetResizable(True)
        scroll.setWidget(self.rows_box)
        self.add_box = QComboBox()
        self.add_box.setObjectName("addFap")
        self.add_box.setEditable(True)
        self.add_box.setInsertPolicy(QComboBox.InsertPolicy.NoInsert)
        line, completer = self.add_box.lineEdit(), self.add_box.completer()
        assert line is not None and completer is not None  # an editable box has both
        line.setPlaceholderText("Add a FAP (3-68): type a number or a name")
        completer.setFilterMode(Qt.MatchFlag.MatchContains)
        completer.setCompletionMode(QCompleter.CompletionMode.PopupCompletion)
        add = QPushButton("Add")
        add.setObjectName("addButton")
        add.clicked.connect(self._add)
        line.returnPressed.connect(self._add)
        add_row = QHBoxLayout()
        add_row.addWidget(self.add_box, 1)
        add_row.addWidget(add)
        box = QWidget()
        layout = QVBoxLayout(box)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(scroll, 1)
        layout.addLayout(add_row)
        return box

    def _build_save_row(self) -> QVBoxLayout:
        self.reason = QLineEdit()
        self.reason.setObjectName("reason")
        self.reason.setPlaceholderText("Why it changes (required), e.g. 'eyes should close'")
        self.reason.textChanged.connect(self._reason)
        self.message = QLabel("")
        self.message.setObjectName("editorMessage")
        self.message.setWordWrap(True)
        self.message.setStyleSheet("color: #c92a2a")
        self.changes = QLabel("")
        self.changes.setObjectName("editorChanges")
        self.changes.setWordWrap(True)
        self.reduced_note = QLabel("")
        self.reduced_note.setObjectName("editorReduced")
        self.reduced_note.setWordWrap(True)
        self.reduced_note.setStyleSheet("color: #e67700")
        self.save_button = QPushButton("Save revision")
        self.save_button.setObjectName("saveRevision")
        self.save_button.clicked.connect(self.save)
        revert = QPushButton("Revert")
        revert.setObjectName("revert")
        revert.clicked.connect(self._revert)
        buttons = QHBoxLayout()
        buttons.addWidget(self.reason, 1)
        buttons.addWidget(revert)
        buttons.addWidget(self.save_button)
        out = QVBoxLayout()
        out.addWidget(self.changes)
        out.addWidget(self.reduced_note)
        out.addWidget(self.message)
        out.addLayout(buttons)
        return out

    # -- model to widgets ----------------------------------------------------------------------

    def open_current(self) -> None:
        """Correct the candidate on screen (and its sample's values)."""
        c = self.corrections.controller
        editor = self.corrections.for_current()
        target = editor.source.target
        still = c.plan.key_for(target, heatmap=False) if target is not None else None
        self.open(editor, c.display.view, c.display.main_size, still)

    def open_profile(self, name: str) -> None:
        """Correct a profile of the archetype library."""
        c = self.corrections.controller
        self.open(self.corrections.for_profile(name), c.display.view, c.display.main_size, None)

    def save(self) -> None:
        """Store the correction; a refusal (the core's, or the store's) is said in the panel
        and nothing is stored."""
        if self.editor is None:
            return
        try:
            made = self.corrections.save(self.editor)
        except FapreviewError as err:
            self.show_message(message_for(err))
            return
        kind = self.editor.source.kind
        text = (f"stored as library profile {made}" if kind == "archetype"
                else f"stored as candidate {made} (a revision; the review shows it)")
        if kind == "archetype":
            self.set_profiles(self.corrections.profile_names())
            self._guarded(self.open_profile, str(made))
        else:
            self._guarded(self.open_current)
        self.show_message(text)
        self.saved.emit(text)

    def _guarded(self, fn: Callable[..., Any], *args: Any) -> None:
        try:
            fn(*args)
        except FapreviewError as err:
            self.show_message(message_for(err))

    def open(self, editor: Editor, view: View, size: int, still: RenderKey | None) -> None:
        """Correct ``editor``'s source from now on."""
        self.editor, self.view, self.render_size, self.still = editor, view, size, still
        self.reason.blockSignals(True)
        self.reason.setText(editor.reason)
        self.reason.blockSignals(False)
        self._rebuild_rows()
        self._show_editor()
        self.keysChanged.emit()

    def set_profiles(self, names: list[str]) -> None:
        current = self.profiles.currentText()
        self.profiles.clear()
        self.profiles.addItems(names)
        if current in names:
            self.profiles.setCurrentText(current)

    def _rebuild_rows(self) -> None:
        """One row per FAP of the correction (kept when the FAPs are the same), and the FAPs
        that can be added."""
        if self.editor is not None and set(self.rows) == set(self.editor.ranges):
            self._fill_add_box()
            return
        for row in self.rows.values():
            self.rows_layout.removeWidget(row)
            row.deleteLater()
        self.rows = {}
        if self.editor is None:
            return
        for i, r in enumerate(self.editor.rows()):
            row = FapEditRow(r.fap)
            row.rangeEdited.connect(self._range)
            row.valueEdited.connect(self._value)
            row.typedBad.connect(self._typed_bad)
            row.dropRequested.connect(self._drop)
            row.dragging.connect(self._drag)
            self.rows_layout.insertWidget(i, row)
            self.rows[r.fap] = row
        self._fill_add_box()

    def _fill_add_box(self) -> None:
        assert self.editor is not None
        self.add_box.clear()
        self.add_box.addItems([label for _n, label in self.editor.fap_choices()])
        self.add_box.setCurrentIndex(-1)

    def _show_editor(self) -> None:
        e = self.editor
        self.save_button.setEnabled(e is not None)
        if e is None:
            self.title.setText("Nothing to correct yet: press E on a sample, or pick a profile "
                               "of the library")
            return
        kind = "library profile" if e.source.kind == "archetype" else "candidate"
        self.title.setText(f"Correcting the {kind} {e.source.label}"
                           + ("" if e.edits_values else " (the face shows its range centres)"))
        self.save_button.setText("Save corrected profile" if e.source.kind == "archetype"
                                 else "Save revision")
        for r in e.rows():
            self.rows[r.fap].show_row(r, e.edits_values)
        self._show_check()
        self.generated.setVisible(e.side_by_side or e.showing == "generated")
        self.corrected.setVisible(e.side_by_side or e.showing == "corrected")
        right = "difference map" if self.difference.isChecked() else "corrected face"
        self.face_caption.setText(f"generated | {right.split()[0]}" if e.side_by_side else
                                  f"showing the {'generated face' if e.showing == 'generated' else right}")

    def _show_check(self) -> None:
        assert self.editor is not None
        message, changes = self.editor.verdict()
        self.message.setText(message)
        self.changes.setText(changes)
        self.show_reductions()

    def show_reductions(self) -> None:
        """Before the correction is saved: the FAPs of the corrected face the head draws less
        than asked (known once its render, which brings the drawing along, is back)."""
        e = self.editor
        face = None if e is None else \
            self.corrections.controller.drawings.of(e.preview_values(), ask=False)
        text = "" if face is None else face.warning()
        self.reduced_note.setText(f"The corrected face: {text}" if text else "")

    def show_message(self, text: str) -> None:
        """A message where the expert is looking (a refused save, what was stored)."""
        self.message.setText(text)

    # -- render keys ---------------------------------------------------------------------------

    def keys(self) -> list[RenderKey]:
        """What the panel shows, most urgent first: the corrected face (smaller while a handle
        is held), then the generated one."""
        e = self.editor
        if e is None:
            return []
        size = DRAG_SIZE if self.dragging else self.render_size
        corrected = (e.difference_key(self.view, size) if self.difference.isChecked()
                     else e.corrected_key(self.view, size))
        generated = e.generated_key(self.view, self.render_size, self.still)
        self.corrected.want(corrected)
        self.generated.want(generated)
        return [corrected, generated]

    def offer(self, key: RenderKey, image: QImage) -> None:
        self.corrected.offer(key, image)
        self.generated.offer(key, image)

    # -- widgets to model ----------------------------------------------------------------------

    def _edit(self, fn: Callable[..., Any], *args: Any) -> None:  # an Editor method
        if self.editor is None:
            return
        try:
            fn(*args)
        except FapreviewError as err:
            self.show_message(message_for(err))
            return
        self._show_editor()
        self.keysChanged.emit()

    def _range(self, fap: int, lo: int, hi: int) -> None:
        assert self.editor is not None
        self._edit(self.editor.set_range, fap, lo, hi)

    def _typed_bad(self, fap: int, which: str, text: str) -> None:
        self.show_message(f"FAP {fap}: the {which} must be a whole number, got {text!r}")

    def _value(self, fap: int, value: int) -> None:
        assert self.editor is not None
        self._edit(self.editor.set_value, fap, value)

    def _drop(self, fap: int) -> None:
        assert self.editor is not None
        self._edit(self.editor.drop, fap)
        self._rebuild_rows()
        self._show_editor()

    def _add(self) -> None:
        if self.editor is None:
            return
        text = self.add_box.currentText().strip()
        try:
            self.editor.add(text.split()[0] if text else "")
        except FapreviewError as err:
            self.show_message(message_for(err))
            return
        self._rebuild_rows()
        self._show_editor()
        self.keysChanged.emit()

    def undo(self) -> str:
        """Ctrl+Z in the Correct tab: the newest edit taken back (never a verdict), said in the
        panel; what was said."""
        what = None if self.editor is None else self.editor.undo()
        if what is not None:
            self._rebuild_rows()
            self._show_editor()
            self.keysChanged.emit()
        text = "nothing to undo in the editor" if what is None else f"undid {what}"
        self.show_message(text)
        return text

    def _revert(self) -> None:
        if self.editor is not None:
            self.editor.revert()
            self._rebuild_rows()
            self._show_editor()
            self.keysChanged.emit()

    def _reason(self, text: str) -> None:
        if self.editor is not None:
            self.editor.set_reason(text)
            self._show_check()

    def _drag(self, held: bool) -> None:
        self.dragging = held
        if not held:
            self.keysChanged.emit()  # the full-size render follows on release

    def toggle_flicker(self) -> None:
        self.flicker.toggle()

    def _flicker(self, on: bool) -> None:
        if self.editor is not None:
            self.editor.showing = "generated" if on else "corrected"
            self._show_editor()

    def _difference(self, _on: bool) -> None:
        if self.editor is not None:
            self._show_editor()
            self.keysChanged.emit()

    def _side_by_side(self, on: bool) -> None:
        if self.editor is not None:
            self.editor.side_by_side = on
            self._show_editor()
