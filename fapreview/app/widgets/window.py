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

from PySide6.QtCore import QCoreApplication, QEvent, QObject, Qt, QTimer, Signal
from PySide6.QtGui import QAction, QCloseEvent, QKeySequence
from PySide6.QtWidgets import (QApplication, QLabel, QMainWindow, QSplitter, QTabWidget,
                               QVBoxLayout, QWidget)

from ...core.errors import FapreviewError
from ...core.lexicon import ARCHETYPES
from ...core.review_terms import Target, VIEWS
from ...core.ruleset import RuleSet
from ..model.compare import ComparePages
from ..model.context import context_faces
from ..model.controller import ReviewController
from ..model.correcting import Corrections
from ..model.reading import export_scope
from ..model.ports import AlreadyStoredError, EnginePort, RenderPort, StorePort
from ..model.render_queue import RenderQueue
from ..model.request_choices import wheel_pair
from ..model.shortcuts import SHORTCUTS
from .already_stored import AlreadyStoredBox
from .candidate_list import CandidateList
from .comment_field import CommentBinding
from .compare_grid import CompareGrid
from .editor_panel import EditorPanel
from .errors import ErrorChannel
from .export_dialog import ExportDialog
from .face_view import FaceView
from .fap_table import FapTable
from .help_dialog import HelpDialog
from .open_dialog import OpenDialog
from .player import Playback
from . import reductions
from .poster import Poster
from .request_form import RequestForm
from .panel_actions import PanelActions
from .review_tab import ReviewTab
from .reviewer_dialog import ReviewerDialog
from . import window_keys
from .window_renders import Renders, Tabs
from .store_status import StoreStatus
from .study_mode import StudyWindow
from .undo_action import UndoAction

#: How often a window looks for others' changes (a cheap look; then only what changed is read).
SYNC_INTERVAL_MS = 250
#: The compare grid's arrow keys: action name -> (rows, columns) the selection moves.
GRID_MOVES = {"next": (0, 1), "previous": (0, -1), "next_candidate": (1, 0),
              "previous_candidate": (-1, 0)}
#: The same keys in the review: action name -> (controller method, step).
STEPS = {"next": ("go", 1), "previous": ("go", -1), "next_candidate": ("go_candidate", 1),
         "previous_candidate": ("go_candidate", -1)}


class MainWindow(QMainWindow):
    firstRender = Signal()  # the large view painted its first wanted render
    renders: Renders  # made once the views are built (the queue's start waits for it)

    def __init__(self, controller: ReviewController, render: RenderPort | None,
                 errors: ErrorChannel, *,
                 open_store: Callable[[str], StorePort] | None = None,
                 is_server: Callable[[str], bool] | None = None,
                 engines: Callable[[StorePort], EnginePort] | None = None) -> None:
        super().__init__()
        self.controller = controller
        self.engines = engines  # the export's glTF, ARKit and FACS files, over the open store
        self.render_port = render  # (not self.render: QWidget.render is Qt's)
        self.errors = errors
        self.open_store = open_store
        self.setObjectName("mainWindow")
        self.poster = Poster(self)
        # the service's start is posted to this thread, so self.renders exists by then
        self.queue = RenderQueue(render, self.poster.post, cache=controller.session,
                                 on_started=lambda err: self.renders.started(err))
        self.corrections = Corrections(controller)
        self.dialogs: dict[str, QWidget] = {}
        errors.show_in(self)
        self.status = self.statusBar()

        self._build()
        # no peeking's lead view, the study mode, the Results tab
        self.panel = PanelActions(controller, render, errors, self, self.status, self.tabs)
        self.renders = self._make_renders()  # what to render, and where each render goes
        reductions.wire(self)  # every face and the FAP table say what the head draws less
        self.undo_action = UndoAction(controller, self.tabs, (self.review, self.grid), self.editor,
                                      self.status, errors, self)  # Ctrl+Z, by the tab on screen
        self.store_status = StoreStatus(controller, self.status, errors, self.poster.post,
                                        use_role=self.set_reviewer, retitle=self.update_title,
                                        open_store=open_store, is_server=is_server, parent=self)
        controller.session.link.post = self.poster.post  # probes of a store out of reach answer here
        self._make_actions()
        controller.subscribe(self._on_changed)
        self._app().installEventFilter(self)
        self._filter_installed = True
        self._on_changed({"items", "statuses", "position", "display"})
        self.update_title()
        # Another window or process on the same database: notice its candidates and verdicts.
        self.sync_timer = QTimer(self)
        self.sync_timer.setInterval(SYNC_INTERVAL_MS)
        self.sync_timer.timeout.connect(self.store_status.tick)
        self.sync_timer.start()

    # -- building ------------------------------------------------------------------------------

    def _build(self) -> None:
        left = self._build_request_side()
        self.tabs = QTabWidget()
        self.tabs.setObjectName("tabs")
        self.tabs.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.tabs.addTab(self._build_review_tab(), "Review")
        self.tabs.addTab(self._build_compare_tab(), "Compare")
        self.editor = EditorPanel(self.corrections)
        self.editor.setObjectName("editorPanel")
        self.editor.saved.connect(lambda text: self.status.showMessage(text, 6000))
        self.editor.set_profiles(self.corrections.profile_names())
        self.tabs.addTab(self.editor, "Correct")
        self.tabs.currentChanged.connect(lambda _i: self._on_changed({"position"}))
        self.table = FapTable()
        self.lineage = QLabel("")
        self.lineage.setObjectName("lineage")
        self.lineage.setWordWrap(True)
        right = QWidget()
        rl = QVBoxLayout(right)
        rl.setContentsMargins(0, 0, 0, 0)
        rl.addWidget(self.lineage)
        rl.addWidget(self.table, 1)
        splitter = QSplitter(Qt.Orientation.Horizontal)
        splitter.addWidget(left)
        splitter.addWidget(self.tabs)
        splitter.addWidget(right)
        for i, stretch in enumerate((0, 1, 0)):
            splitter.setStretchFactor(i, stretch)
        splitter.setSizes([270, 610, 400])
        self.setCentralWidget(splitter)
        self.resize(1280, 860)
        self.face.setFocus()

    def _build_request_side(self) -> QWidget:
        """Left: the request form above the candidate list."""
        c = self.controller
        emotions = sorted(set(ARCHETYPES) | set(c.library))
        self.form = RequestForm(c.lexicon, emotions,
                                lambda a, e: wheel_pair(c.lexicon, c.library, a, e),
                                rule_sets=self._kept_rule_sets())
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
        """Centre: the header, the large face (and its context on K), the view controls, the
        player, the comment and the buttons."""
        self.review = review = ReviewTab()
        self.header, self.face, self.comment = review.header, review.face, review.comment
        self.view_front, self.view_three = review.view_front, review.view_three
        self.view_group, self.heat = review.view_group, review.heat
        self.comment_binding = CommentBinding(self.controller, self.comment)
        review.xface.toggled.connect(self.errors.guard(
            lambda on: self.controller.set_player("xface" if on else "generic")))
        review.action.connect(lambda name: self.errors.guard(getattr(self, name))())
        self.view_group.idClicked.connect(
            self.errors.guard(lambda i: self.controller.set_view(VIEWS[i])))
        self.heat.toggled.connect(self.errors.guard(self.controller.set_heatmap))
        review.context_box.toggled.connect(lambda _on: self._on_changed({"context"}))
        self.playback = Playback(self.controller, self.queue, self.face, self.render_port, self.errors,
                                 self.poster.post, parent=self)
        self.playback.clipSaved.connect(
            lambda path: self.status.showMessage(f"clip written to {path}", 8000))
        review.add_player(self.playback.bar)
        return review

    def _build_compare_tab(self) -> QWidget:
        self.grid = CompareGrid(ComparePages(self.controller))
        self.grid.pages.is_cached = lambda key: self.queue.cached(key) is not None  # at hand
        self.grid.setObjectName("compareGrid")
        self.grid.verdictGiven.connect(self.errors.guard(self._grid_verdict))
        self.grid.enlarge.connect(self.errors.guard(self._enlarge))
        return self.grid

    def _make_renders(self) -> Renders:
        tabs = Tabs(self.tabs.currentWidget, self.review, self.review.context_keys, self.grid,
                    self.grid.keys, self.editor, self.editor.keys)
        renders = Renders(self.controller, self.queue, self.render_port, self.face, self.playback,
                          tabs, (self.face, self.grid, self.review, self.editor, self.playback),
                          self.errors, self.status, self.firstRender.emit)
        for changed in (self.editor.keysChanged, self.playback.changed, self.grid.keysChanged):
            changed.connect(renders.request)
        self.face.painted.connect(renders.painted)
        self.tabs.currentChanged.connect(lambda _i: renders.ask_cannot_show())
        return renders

    def _make_actions(self) -> None:
        menus: dict[str, Any] = {}
        for title in ("File", "Request", "Review", "View", "Study", "Help"):
            menus[title] = self.menuBar().addMenu(title)
        for sc in SHORTCUTS:  # each action is the window's child "action_<name>"
            action = QAction(sc.text, self)
            action.setObjectName(f"action_{sc.name}")
            action.setShortcuts([QKeySequence(k) for k in sc.keys])
            action.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
            action.triggered.connect(self.errors.guard(getattr(self, sc.name)))
            menus[sc.menu].addAction(action)
            self.addAction(action)
        lead = self.findChild(QAction, "action_toggle_lead_view")
        assert lead is not None  # made just above, from SHORTCUTS
        self.panel.actions_made(lead)

    # -- state to widgets ----------------------------------------------------------------------

    def _on_changed(self, what: set[str]) -> None:
        c = self.controller
        if "items" in what or ("statuses" in what and c.statuses.shown_touched() is None):
            self.list.refresh()
        elif "statuses" in what:
            self.list.refresh_targets(c.statuses.shown_touched() or set())
        elif "position" in what:
            self.list.follow()
        if what & {"items", "position", "head", "statuses"}:
            self.table.set_rows(c.fap_rows())
        if what & {"items", "position"}:
            cand = c.current_candidate
            steps = self.corrections.lineage(cand.id) if cand is not None else []
            self.lineage.setText(self.corrections.lineage_text(cand, steps))
            self.lineage.setToolTip(self.corrections.lineage_detail(steps))
        if what & {"library"}:
            self.form.set_emotions(sorted(set(ARCHETYPES) | set(c.library)))
            self.form.set_rule_sets(self._kept_rule_sets())
            self.editor.set_profiles(self.corrections.profile_names())
        if what & {"items", "position", "display"}:
            self.playback.follow()
        if what & {"items", "position", "display", "context", "library"}:
            self.review.show_context(context_faces(c.current_candidate, c.library, c.display.view)
                                     if self.review.context_on else None)
        self.header.setText(c.header())
        self.header.setToolTip(c.wording.header_tooltip())
        self.comment_binding.show()
        if self.tabs.currentWidget() is self.grid:
            self.grid.refresh(follow="position" in what or "items" in what)
        self.view_group.blockSignals(True)
        (self.view_front if c.display.view == "front" else self.view_three).setChecked(True)
        self.view_group.blockSignals(False)
        for box, on in ((self.heat, c.display.heatmap), (self.review.xface, c.display.player == "xface")):
            box.blockSignals(True)
            box.setChecked(on)
            box.blockSignals(False)
        if what & {"items", "position", "display", "context", "library"}:
            self.renders.request()

    def update_title(self) -> None:
        c = self.controller
        db = c.store.location if c.store is not None else "no database"
        if self.store_status.connecting:
            db = f"connecting to {self.store_status.connecting}..."
        who = c.reviewer or "no reviewer"
        self.setWindowTitle(f"fapreview review — {who} — {db}")

    # -- actions (names match model.shortcuts.SHORTCUTS) ----------------------------------------

    def _in_grid(self) -> bool:
        return self.tabs.currentWidget() is self.grid

    def _judge(self, verdict: str) -> None:
        if self.tabs.currentWidget() is self.editor:
            self.status.showMessage("back to the review (or the compare grid) to judge", 4000)
            return
        c, in_grid = self.controller, self._in_grid()
        advance = not in_grid or self.grid.pages.advance  # the grid keeps its selection, or not
        target = c.judge(verdict, advance=advance)  # type: ignore[arg-type]  # with its comment
        now = c.current_target
        if in_grid and now is not None and now[0] != target[0]:
            c.go_to(target)  # the grid stays on its candidate
        done = "kept, for when the store is back," if c.session.outbox else "stored"
        moved = f"; on to {c.describe(now)}" if in_grid and now not in (None, target) else ""
        self.status.showMessage(f"{verdict} {done} for {c.describe(target)}{moved}", 4000)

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
        self.undo_action.undo()  # an edit or a verdict, by the tab; its comment back in the field

    def _step(self, name: str) -> None:
        """Next / previous sample or candidate (the arrows); in the compare grid they move the
        selection within the candidate (``next``, ``previous``, ``next_candidate`` and
        ``previous_candidate``)."""
        if self._in_grid():
            self.controller.go_to(self.grid.pages.neighbour(*GRID_MOVES[name]))
            return
        method, delta = STEPS[name]
        getattr(self.controller, method)(delta)

    def next(self, *_: Any) -> None:
        self._step("next")

    def previous(self, *_: Any) -> None:
        self._step("previous")

    def next_candidate(self, *_: Any) -> None:
        self._step("next_candidate")

    def previous_candidate(self, *_: Any) -> None:
        self._step("previous_candidate")

    # the panel's actions (PanelActions): View > Lead view, Study > Take a study, the Results tab
    def toggle_lead_view(self, on: Any = None) -> None:
        self.panel.toggle_lead_view(on)

    def take_study(self, study_id: Any = None) -> StudyWindow | None:
        return self.panel.take_study(study_id)

    def show_results(self, *_: Any) -> None:
        self.panel.show_results()

    def comment_focus(self) -> None:
        self.comment.setFocus()

    def toggle_view(self) -> None:
        self.controller.toggle_view()

    def toggle_heatmap(self) -> None:
        self.controller.set_heatmap(not self.controller.display.heatmap)

    def toggle_xface(self) -> None:
        self.controller.set_player("generic" if self.controller.display.player == "xface" else "xface")

    def toggle_compare(self) -> None:
        back = self._in_grid()
        self.tabs.setCurrentWidget(self.review if back else self.grid)
        (self.face if back else self.grid).setFocus()

    def play(self) -> None:
        if self.tabs.currentWidget() is not self.review:
            self.tabs.setCurrentWidget(self.review)
        self.playback.toggle()

    def toggle_context(self) -> None:
        self.review.context_box.toggle()

    def correct(self) -> None:
        """Open the editor on the candidate (and sample) on screen."""
        self.editor.open_current()
        self.tabs.setCurrentWidget(self.editor)

    def toggle_flicker(self) -> None:
        if self.tabs.currentWidget() is self.editor:
            self.editor.toggle_flicker()

    def _kept_rule_sets(self) -> list[RuleSet]:
        """The rule sets the open review keeps, for the request form (none without a review,
        or while it cannot be read: the built-in sets are always offered)."""
        store = self.controller.store
        try:
            return store.rule_sets() if store is not None else []
        except FapreviewError:
            return []

    def find_word(self) -> None:
        self.form.search.setFocus()
        self.form.search.selectAll()

    def generate(self, confirmed: bool = False) -> None:  # asked first if the head must reduce
        ask = None if confirmed else reductions.ask_first(self, lambda: self.generate(True))
        try:
            new = self.controller.generate(self.form.request(), ask)
        except AlreadyStoredError as err:  # nothing stored: offer the stored one instead
            self.dialogs["already_stored"] = AlreadyStoredBox.offer(err, self._enlarge, self)
            return
        if not new:
            return  # asked first (reductions.ask_first)
        self.queue.background(self.controller.plan.batch_keys([c.id for c in new]), self.form.set_progress)
        self.status.showMessage(f"{len(new)} candidate(s) stored; rendering in the background",
                                5000)
        self.face.setFocus()

    def export(self) -> None:
        c = self.controller
        store = c.require_store()
        if c.reviewer is None:
            raise FapreviewError("choose a reviewer first (File > Reviewer...): an export holds "
                                 "what that reviewer may see")
        dialog = ExportDialog(store, Path.cwd() / "export", self.errors, self,
                              engines=None if self.engines is None else self.engines(store),
                              scope=export_scope(c.reviewer, c.statuses.lead_view))
        self.dialogs["export"] = dialog
        dialog.open()

    def open_database(self, path: str | None = None) -> None:
        """Open a file at once, or a server (a ``postgresql://`` URL) in the background."""
        if self.open_store is None:
            return
        if path is None:
            dialog = OpenDialog("", self)
            dialog.accepted.connect(self.errors.guard(lambda: self.open_database(dialog.chosen())))
            self.dialogs["open"] = dialog
            dialog.open()
            return
        self.store_status.open(path)  # a foreign or locked file raises here; the old one stays

    def choose_reviewer(self) -> ReviewerDialog:
        names = self.controller.store.reviewers() if self.controller.store is not None else []
        db = self.controller.store.location if self.controller.store is not None else "none"
        dialog = ReviewerDialog(names, db, self.controller.reviewer, self)
        dialog.accepted.connect(self.errors.guard(lambda: self.set_reviewer(dialog.chosen())))
        self.dialogs["reviewer"] = dialog
        dialog.open()
        return dialog

    def set_reviewer(self, name: str) -> None:
        """Record every verdict under ``name`` from now on (the reviewer dialog, or --reviewer)."""
        self.controller.set_reviewer(name)
        self.panel.reader_changed()  # nothing read as the reviewer before stays on screen
        self.update_title()
        self.activateWindow()  # the keyboard belongs to the review again
        self.face.setFocus()

    def show_help(self) -> None:
        dialog = HelpDialog(self)
        self.dialogs["help"] = dialog
        dialog.open()

    def _grid_verdict(self, target: Target, verdict: str) -> None:
        self.controller.judge(verdict, target=target)  # type: ignore[arg-type]

    def _enlarge(self, target: Target) -> None:
        self.controller.go_to(target)
        self.tabs.setCurrentIndex(0)
        self.face.setFocus()

    # -- events --------------------------------------------------------------------------------

    def eventFilter(self, obj: QObject, event: QEvent) -> bool:
        """The window's own keys (:mod:`window_keys`), before any widget sees them."""
        return window_keys.filter_key(self, obj, event) or super().eventFilter(obj, event)

    @staticmethod
    def _app() -> QCoreApplication:
        app = QApplication.instance()
        assert app is not None  # a window lives in an application
        return app

    def settled(self) -> bool:
        """Every face on screen shows what it wants (for a screenshot)."""
        return all(f.wanted is None or f.showing_wanted for f in self.findChildren(FaceView)
                   if f.isVisible())

    def closeEvent(self, event: QCloseEvent) -> None:
        # Verdicts are committed as they are given, unless kept while the store is out of reach.
        if not self.store_status.may_close():
            event.ignore()
            return
        self.sync_timer.stop()
        self.queue.close()
        if self._filter_installed:
            self._app().removeEventFilter(self)
            self._filter_installed = False
        for d in self.dialogs.values():
            d.close()
        super().closeEvent(event)


