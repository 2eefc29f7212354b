"""The main window: composes the request form, the review, the compare grid, the FAP table and the
candidate list over one :class:`ReviewController` and one :class:`RenderQueue`.

The window holds no rule, render or SQL logic: it forwards input to the controller, asks the queue
for the renders the controller lists, and shows what comes back. It knows the render service and
the store only through their ports. Every slot runs under the error channel, so a failure becomes
a message and the window stays usable.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from PySide6.QtCore import QEvent, QObject, Qt, QTimer, Signal
from PySide6.QtGui import QAction, QCloseEvent, QKeyEvent, QKeySequence
from PySide6.QtWidgets import (QAbstractSpinBox, QApplication, QButtonGroup, QCheckBox,
                               QComboBox, QFileDialog, QHBoxLayout, QLabel, QLayout, QLineEdit,
                               QMainWindow, QPushButton, QRadioButton, QSizePolicy, QSplitter,
                               QTabWidget, QTextEdit, QVBoxLayout, QWidget)

from ...core.errors import FapreviewError
from ...core.lexicon import ARCHETYPES
from ..model.compare import ComparePages
from ..model.controller import ReviewController
from ..model.messages import message_for
from ..model.ports import VIEWS, RenderKey, Rendered, RenderPort, StorePort, Target
from ..model.render_queue import RenderQueue
from ..model.request_choices import wheel_pair
from ..model.shortcuts import SHORTCUTS
from .candidate_list import CandidateList
from .compare_grid import CompareGrid
from .errors import ErrorChannel
from .export_dialog import ExportDialog
from .face_view import FaceView
from .fap_table import FapTable
from .help_dialog import HelpDialog
from .poster import Poster
from .request_form import RequestForm
from .reviewer_dialog import ReviewerDialog

#: How often a window looks for what other windows or processes stored (a cheap PRAGMA).
SYNC_INTERVAL_MS = 2000

#: The review tab's buttons: (action name, label); the names are the window's methods.
REVIEW_BUTTONS = (("previous", "< Prev"), ("approve", "Approve (A)"), ("reject", "Reject (R)"),
                  ("skip", "Skip (S)"), ("undo", "Undo"), ("next", "Next >"))


class MainWindow(QMainWindow):
    firstRender = Signal()  # the large view painted its first wanted render

    def __init__(self, controller: ReviewController, render: RenderPort | None,
                 errors: ErrorChannel, *,
                 open_store: Callable[[str], StorePort] | None = None) -> None:
        super().__init__()
        self.controller = controller
        self.render = render
        self.errors = errors
        self.open_store = open_store
        self.setObjectName("mainWindow")
        self.poster = Poster(self)
        self.queue = RenderQueue(render, self.poster.post, cache=controller,
                                 on_started=self._render_started)
        self._first_render_done = False
        self._reported: set[str] = set()
        self.dialogs: dict[str, QWidget] = {}
        errors.show_in(self)

        self._build()
        self._make_actions()
        controller.subscribe(self._on_changed)
        QApplication.instance().installEventFilter(self)
        self._filter_installed = True
        self._on_changed({"items", "statuses", "position", "display"})
        self._update_title()
        # Another window or process on the same database: notice its candidates and verdicts.
        self.sync_timer = QTimer(self)
        self.sync_timer.setInterval(SYNC_INTERVAL_MS)
        self.sync_timer.timeout.connect(self._sync)
        self.sync_timer.start()

    # -- building ------------------------------------------------------------------------------

    def _build(self) -> None:
        left = self._build_request_side()
        self.tabs = QTabWidget()
        self.tabs.setObjectName("tabs")
        self.tabs.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.tabs.addTab(self._build_review_tab(), "Review")
        self.tabs.addTab(self._build_compare_tab(), "Compare")
        self.tabs.currentChanged.connect(lambda _i: self._on_changed({"position"}))
        self.table = FapTable()
        splitter = QSplitter(Qt.Orientation.Horizontal)
        splitter.addWidget(left)
        splitter.addWidget(self.tabs)
        splitter.addWidget(self.table)
        for i, stretch in enumerate((0, 1, 0)):
            splitter.setStretchFactor(i, stretch)
        splitter.setSizes([300, 620, 340])
        self.setCentralWidget(splitter)
        self.status = self.statusBar()
        self.resize(1280, 860)
        self.face.setFocus()

    def _build_request_side(self) -> QWidget:
        """Left: the request form above the candidate list."""
        c = self.controller
        emotions = sorted(set(ARCHETYPES) | set(c.library))
        self.form = RequestForm(c.lexicon, emotions,
                                lambda a, e: wheel_pair(c.lexicon, c.library, a, e))
        self.form.generateRequested.connect(self.generate)
        self.list = CandidateList(c)
        self.list.targetChosen.connect(self.errors.guard(c.go_to))
        left = QSplitter(Qt.Orientation.Vertical)
        left.addWidget(self.form)
        left.addWidget(self.list)
        left.setStretchFactor(0, 3)
        left.setStretchFactor(1, 2)
        return left

    def _build_review_tab(self) -> QWidget:
        """Centre: the header, the large face, the view controls, the comment and the buttons."""
        self.header = QLabel("")
        self.header.setObjectName("reviewHeader")
        self.header.setWordWrap(True)
        self.header.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.face = FaceView(minimum=256)
        self.face.setObjectName("face")
        self.face.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.face.painted.connect(self._painted)
        self.comment = QLineEdit()
        self.comment.setObjectName("comment")
        self.comment.setPlaceholderText("Comment for the next verdict (C)")
        self.comment.returnPressed.connect(self.face.setFocus)
        review = QWidget()
        rl = QVBoxLayout(review)
        rl.addWidget(self.header)
        rl.addWidget(self.face, 1)
        rl.addLayout(self._build_view_controls())
        rl.addWidget(self.comment)
        rl.addLayout(self._build_review_buttons())
        return review

    def _build_view_controls(self) -> QLayout:
        """Front / three-quarter and the heat map: they set the controller's display state."""
        self.view_front = QRadioButton("front")
        self.view_three = QRadioButton("three-quarter")
        self.view_group = QButtonGroup(self)
        for i, b in enumerate((self.view_front, self.view_three)):
            self.view_group.addButton(b, i)
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.view_front.setChecked(True)
        self.view_group.idClicked.connect(
            self.errors.guard(lambda i: self.controller.set_view(VIEWS[i])))
        self.heat = QCheckBox("heat map")
        self.heat.setObjectName("heatmap")
        self.heat.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.heat.toggled.connect(self.errors.guard(self.controller.set_heatmap))
        controls = QHBoxLayout()
        for widget in (QLabel("View:"), self.view_front, self.view_three, self.heat):
            controls.addWidget(widget)
        controls.addStretch(1)
        controls.addWidget(QLabel("hold Space: neutral"))
        return controls

    def _build_review_buttons(self) -> QLayout:
        buttons = QHBoxLayout()
        for name, text in REVIEW_BUTTONS:
            b = QPushButton(text)
            b.setObjectName(f"button_{name}")
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            b.clicked.connect(lambda _c=False, n=name: getattr(self, n)())
            buttons.addWidget(b)
        return buttons

    def _build_compare_tab(self) -> QWidget:
        self.grid = CompareGrid(ComparePages(self.controller))
        self.grid.setObjectName("compareGrid")
        self.grid.verdictGiven.connect(self.errors.guard(self._grid_verdict))
        self.grid.enlarge.connect(self.errors.guard(self._enlarge))
        self.grid.keysChanged.connect(self._request_renders)
        return self.grid

    def _make_actions(self) -> None:
        menus: dict[str, Any] = {}
        for title in ("File", "Request", "Review", "View", "Help"):
            menus[title] = self.menuBar().addMenu(title)
        for sc in SHORTCUTS:  # each action is the window's child "action_<name>"
            action = QAction(sc.text, self)
            action.setObjectName(f"action_{sc.name}")
            action.setShortcuts([QKeySequence(k) for k in sc.keys])
            action.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
            action.triggered.connect(self.errors.guard(getattr(self, sc.name)))
            menus[sc.menu].addAction(action)
            self.addAction(action)

    # -- state to widgets ----------------------------------------------------------------------

    def _on_changed(self, what: set[str]) -> None:
        c = self.controller
        if what & {"items", "statuses"}:
            self.list.refresh()
        elif "position" in what:
            self.list.follow()
        if what & {"items", "position", "head"}:
            self.table.set_rows(c.fap_rows())
        self.header.setText(c.header())
        if self.tabs.currentWidget() is self.grid:
            self.grid.refresh(follow="position" in what or "items" in what)
        self.view_group.blockSignals(True)
        (self.view_front if c.view == "front" else self.view_three).setChecked(True)
        self.view_group.blockSignals(False)
        self.heat.blockSignals(True)
        self.heat.setChecked(c.heatmap)
        self.heat.blockSignals(False)
        if what & {"items", "position", "display"}:
            self._request_renders()

    def _request_renders(self) -> None:
        c = self.controller
        self.face.want(c.shown_key())  # the neutral head until something is generated
        if self.queue.unavailable is not None:
            # no renderer: said once; the review goes on without pictures
            self.face.set_message("Rendering is unavailable: " + self.queue.unavailable
                                  + "\nVerdicts, the FAP table and export still work.")
            return
        keys: list[RenderKey] = []
        if self.tabs.currentWidget() is self.grid:
            keys.extend(self.grid.keys())
        keys.extend(c.main_keys())
        self.queue.want(keys, self._on_render, self._on_render_error)

    def _on_render(self, key: RenderKey, rendered: Rendered) -> None:
        self.face.offer(key, rendered.image)
        self.grid.offer(key, rendered.image)

    def _painted(self, _key: RenderKey) -> None:
        if not self._first_render_done:
            self._first_render_done = True
            self.firstRender.emit()

    def _on_render_error(self, key: RenderKey, err: BaseException) -> None:
        text = message_for(err)
        if key == self.face.wanted:
            self.face.set_message(f"This face could not be rendered:\n{text}")
        if text not in self._reported:
            self._reported.add(text)
            self.errors.report(err, "Rendering failed")

    def _render_started(self, error: BaseException | None) -> None:
        if error is not None:
            self._request_renders()  # says that rendering is unavailable, and why
            self.errors.report(error, "No renderer")
            return
        with self.errors.reporting():
            self.controller.set_cannot_show(self.render.cannot_show() if self.render else {})
        self.status.showMessage("Renderer ready", 3000)

    def _update_title(self) -> None:
        c = self.controller
        db = str(c.store.path) if c.store is not None else "no database"
        who = c.reviewer or "no reviewer"
        self.setWindowTitle(f"fapreview review — {who} — {db}")

    # -- actions (names match model.shortcuts.SHORTCUTS) ----------------------------------------

    def _judge(self, verdict: str) -> None:
        target = self.controller.judge(verdict, self.comment.text())  # type: ignore[arg-type]
        self.comment.clear()
        self.status.showMessage(f"{verdict} stored for {target[0]}"
                                + (f"/{target[1]}" if target[1] is not None else ""), 4000)

    def _sync(self) -> None:
        try:
            if self.controller.sync():
                self.status.showMessage("updated with what another window or process stored", 4000)
        except FapreviewError as err:  # a busy database now is no reason for a dialog every 2 s
            self.status.showMessage(f"could not look for other windows' changes: {err}", 4000)

    def reload(self) -> None:
        self.controller.reload()
        self.status.showMessage("reloaded from the database", 3000)

    def approve(self) -> None:
        self._judge("approve")

    def reject(self) -> None:
        self._judge("reject")

    def skip(self) -> None:
        self._judge("skip")

    def undo(self) -> None:
        target = self.controller.undo()
        self.status.showMessage("nothing to undo" if target is None else
                                f"undid your verdict on {target[0]}"
                                + (f"/{target[1]}" if target[1] is not None else ""), 4000)

    def next(self) -> None:
        self.controller.go(1)

    def previous(self) -> None:
        self.controller.go(-1)

    def next_candidate(self) -> None:
        self.controller.go_candidate(1)

    def previous_candidate(self) -> None:
        self.controller.go_candidate(-1)

    def comment_focus(self) -> None:
        self.comment.setFocus()

    def toggle_view(self) -> None:
        self.controller.toggle_view()

    def toggle_heatmap(self) -> None:
        self.controller.set_heatmap(not self.controller.heatmap)

    def toggle_compare(self) -> None:
        self.tabs.setCurrentIndex(1 - self.tabs.currentIndex())

    def find_word(self) -> None:
        self.form.search.setFocus()
        self.form.search.selectAll()

    def generate(self) -> None:
        request = self.form.request()
        new = self.controller.generate(request)
        ids = [c.id for c in new]
        self.queue.background(self.controller.batch_keys(ids), self.form.set_progress)
        self.status.showMessage(f"{len(new)} candidate(s) stored; rendering in the background",
                                5000)
        self.face.setFocus()

    def export(self) -> None:
        store = self.controller.require_store()
        default = Path.cwd() / "export"
        dialog = ExportDialog(store, default, self.errors, self)
        self.dialogs["export"] = dialog
        dialog.open()

    def open_database(self, path: str | None = None) -> None:
        if self.open_store is None:
            return
        if path is None:
            path, _ = QFileDialog.getSaveFileName(
                self, "Open or create a review database", "", "SQLite (*.sqlite3 *.db);;All (*)",
                options=QFileDialog.Option.DontConfirmOverwrite)
            if not path:
                return
        new = self.open_store(path)  # a foreign or locked file raises here; the old one stays
        self.controller.set_store(new)  # the review and the render cache move; the old one closes
        self._update_title()
        self.status.showMessage(f"opened {new.path}", 4000)

    def choose_reviewer(self) -> ReviewerDialog:
        names = self.controller.store.reviewers() if self.controller.store is not None else []
        db = str(self.controller.store.path) if self.controller.store is not None else "none"
        dialog = ReviewerDialog(names, db, self.controller.reviewer, self)
        dialog.accepted.connect(self.errors.guard(lambda: self.set_reviewer(dialog.chosen())))
        self.dialogs["reviewer"] = dialog
        dialog.open()
        return dialog

    def set_reviewer(self, name: str) -> None:
        """Record every verdict under ``name`` from now on (the reviewer dialog, or --reviewer)."""
        self.controller.set_reviewer(name)
        self._update_title()
        self.activateWindow()  # the keyboard belongs to the review again
        self.face.setFocus()

    def show_help(self) -> None:
        dialog = HelpDialog(self)
        self.dialogs["help"] = dialog
        dialog.open()

    def _grid_verdict(self, target: Target, verdict: str) -> None:
        self.controller.judge(verdict, self.comment.text(), target=target)  # type: ignore[arg-type]
        self.comment.clear()

    def _enlarge(self, target: Target) -> None:
        self.controller.go_to(target)
        self.tabs.setCurrentIndex(0)
        self.face.setFocus()

    # -- events --------------------------------------------------------------------------------

    def eventFilter(self, obj: QObject, event: QEvent) -> bool:
        """Hold Space for the neutral face (press and release; auto-repeats swallowed), unless a
        text field has the keyboard."""
        kind = event.type()
        if kind in (QEvent.Type.KeyPress, QEvent.Type.KeyRelease) \
                and isinstance(event, QKeyEvent) and event.key() == Qt.Key.Key_Space \
                and isinstance(obj, QWidget) and obj.window() is self \
                and not self._typing():
            if not event.isAutoRepeat():
                with self.errors.reporting():
                    self.controller.set_neutral(kind == QEvent.Type.KeyPress)
            return True
        if kind == QEvent.Type.KeyPress and isinstance(event, QKeyEvent) \
                and event.key() == Qt.Key.Key_Escape and obj is self.comment:
            self.face.setFocus()
            return True
        return super().eventFilter(obj, event)

    @staticmethod
    def _typing() -> bool:
        w = QApplication.focusWidget()
        return isinstance(w, (QLineEdit, QTextEdit, QAbstractSpinBox)) or \
            (isinstance(w, QComboBox) and w.isEditable())

    def closeEvent(self, event: QCloseEvent) -> None:
        # Verdicts are committed as they are given; nothing to save here.
        self.sync_timer.stop()
        self.queue.close()
        if self._filter_installed:
            QApplication.instance().removeEventFilter(self)
            self._filter_installed = False
        for d in self.dialogs.values():
            d.close()
        super().closeEvent(event)
