"""``fapreview-app`` / ``python -m fapreview.app``: the expert review window.

The one module that composes the app's rooms: the model, the adapters over the store and the
render service, and the widgets. Start-up order matters for the time to the first face: the render
service (GL context, head) is started on its own thread first, then Qt and the window are built
while it warms up.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable

    from PySide6.QtWidgets import QApplication

    from ..core.lexicon import Lexicon
    from ..core.library import Library
    from .adapters.render import RenderAdapter
    from .adapters.store import StoreAdapter
    from .model.ports import EnginePort, StorePort
    from .widgets.errors import ErrorChannel
    from .widgets.window import MainWindow

T0 = time.perf_counter()
SHOW = ("player", "editor", "context", "compare", "compare-difference", "difference", "revision",
        "xface", "results")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="fapreview-app",
        description="Review candidate facial expressions: generate, judge, compare, export.")
    p.add_argument("--db", metavar="PATH|URL",
                   help="the review: an SQLite file or a postgresql://USER@HOST:PORT/DATABASE "
                        "server (default: $FAPREVIEW_DB or db/fapreview.sqlite3)")
    p.add_argument("--reviewer", metavar="NAME", help="record verdicts under NAME (else asked)")
    p.add_argument("--library", metavar="FILE", help="an archetype profile library to use instead")
    p.add_argument("--add-library", metavar="FILE", action="append", default=[],
                   help="add the profiles of FILE (e.g. an export's profiles.json); repeatable")
    p.add_argument("--lexicon", metavar="FILE", help="a lexicon file that adds or overrides words")
    p.add_argument("--mesh", metavar="DIR", help="another head directory (same form as meshes/)")
    p.add_argument("--generate", metavar="TERM",
                   help="generate candidates for TERM on start (e.g. for a screenshot)")
    p.add_argument("--screenshot", metavar="PNG",
                   help="start, wait for the first render on screen, save a grab of the window, "
                        "quit (exit status 1 if no render came within --timeout)")
    p.add_argument("--show", choices=SHOW, metavar="|".join(SHOW),
                   help="with --screenshot: open this first (the player mid-clip, the editor with "
                        "a correction side by side, the context faces, the compare grid (its first "
                        "two samples against their range centres), the editor's difference map, "
                        "the review of the revision it saves, the faces as Xface shows them)")
    p.add_argument("--timeout", type=float, default=60.0, metavar="S",
                   help="with --screenshot: how long to wait for the first render (60)")
    p.add_argument("--no-render", action="store_true",
                   help="do not start the renderer (review without pictures)")
    p.add_argument("--study", type=int, metavar="ID",
                   help="take recognition study ID, full screen, and nothing else (a panel member)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    from .adapters.render import RenderAdapter
    render = None if args.no_render else RenderAdapter(args.mesh)  # warms up while Qt starts

    from PySide6.QtWidgets import QApplication

    from .widgets.errors import ErrorChannel

    existing = QApplication.instance()
    app = existing if isinstance(existing, QApplication) else QApplication([sys.argv[0]])
    app.setApplicationName("fapreview")
    errors = ErrorChannel()
    errors.install_hooks()
    if args.study is not None:
        from .study_main import run_study
        try:
            return run_study(args, app, render, errors)
        finally:
            if render is not None:
                render.close()
    data = _load_data(args)
    if data is None:
        return 2
    window = _make_window(args, data, render, errors)
    status = _schedule(args, app, window, errors)
    try:
        app.exec()
    finally:
        window.close()
        if render is not None:
            render.close()
        window.controller.close()
    return status["code"]


def _load_data(args: argparse.Namespace) -> tuple[Lexicon, Library] | None:
    """The lexicon and the library; None (after saying why) when a file given cannot be used."""
    from PySide6.QtWidgets import QMessageBox

    from ..core.errors import FapreviewError
    from ..core.lexicon import load_lexicon
    from ..core.library import load_library

    try:
        return load_lexicon(args.lexicon), load_library(args.library, args.add_library)
    except FapreviewError as err:
        QMessageBox.critical(None, "fapreview", f"{err}\n\nFix the file or start without it.")
        print(f"fapreview-app: {err}", file=sys.stderr)
        return None


def _open_store(path: str | None, errors: ErrorChannel) -> StoreAdapter | None:
    """The database, or None when it cannot be opened: the window then says why and offers
    File > Open database."""
    from ..core.errors import FapreviewError
    from .adapters.store import StoreAdapter

    try:
        return StoreAdapter.open(path)
    except FapreviewError as err:
        errors.report(err, "Cannot open the database")
        return None


def _make_window(args: argparse.Namespace, data: tuple[Lexicon, Library],
                 render: RenderAdapter | None, errors: ErrorChannel) -> MainWindow:
    """The window over a controller of the database, shown, with its reviewer (asked for when
    none is given and a database is open)."""
    from .adapters.store import StoreAdapter
    from .model.controller import ReviewController
    from .model.library_source import LibrarySource
    from .widgets.window import MainWindow

    target = str(args.db or StoreAdapter.default_target())
    server = StoreAdapter.is_server(target)  # opened in the background: it may take seconds
    store = None if server else _open_store(args.db, errors)
    reviewer = (args.reviewer or "").strip() or ("demo" if args.generate and args.screenshot else None)
    lexicon, files = data
    controller = ReviewController(lexicon, files, None, reviewer)
    controller.load_library = LibrarySource(files, lambda: controller.store)  # + corrected ones
    with errors.reporting():  # one read of the review, as this reviewer, and of its library
        controller.set_store(store)
    window = MainWindow(controller, render, errors, open_store=StoreAdapter.open,
                        is_server=StoreAdapter.is_server, engines=_engines(args.mesh))
    window.show()
    if server:
        window.open_database(target)  # "connecting to ..."; the reviewer is its role by default
    elif not reviewer and store is not None and not args.screenshot:
        window.choose_reviewer()
    return window


def _engines(mesh: str | None) -> Callable[[StorePort], EnginePort]:
    """The export dialog's glTF, ARKit and FACS files over the open store, with the app's head."""
    def over(store: StorePort) -> EnginePort:
        from typing import cast

        from .adapters.engines import EngineAdapter

        return EngineAdapter.over(cast("StoreAdapter", store), mesh)  # the app's only store port
    return over


def _schedule(args: argparse.Namespace, app: QApplication, window: MainWindow,
              errors: ErrorChannel) -> dict[str, int]:
    """What happens once the event loop runs: --generate, the first-render line the benchmark
    reads, and --screenshot. The exit status is filled in as it happens."""
    from PySide6.QtCore import QTimer

    status = {"code": 0}
    if args.generate:
        def start() -> None:
            with errors.reporting():
                window.form.set_term(args.generate)
                window.generate()
        QTimer.singleShot(0, start)

    def first_render() -> None:
        print(f"first render on screen after {time.perf_counter() - T0:.3f} s "
              "(from the start of fapreview.app.main)", flush=True)

    window.firstRender.connect(first_render)
    if args.screenshot:
        def grab(ok: bool) -> None:
            window.grab().save(args.screenshot)
            if not ok:
                print(f"fapreview-app: no render within {args.timeout:g} s; saved the window "
                      "anyway", file=sys.stderr)
                status["code"] = 1
            app.quit()
        # a short pause after the first render lets the background fill the compare grid, etc.;
        # with --show, what it opens is set up and the shot waits until its faces are rendered
        def shot() -> None:
            if args.show:
                with errors.reporting():
                    show(window, args.show)
                wait_settled(window, lambda: grab(True))
            else:
                QTimer.singleShot(300, lambda: grab(True))
        window.firstRender.connect(shot)
        QTimer.singleShot(int(args.timeout * 1000), lambda: grab(False))
    return status


def show(window: MainWindow, what: str) -> None:
    """Open what --show names, as an expert would (for the README's screenshots)."""
    if what in ("compare", "compare-difference"):
        window.toggle_compare()
        if what == "compare-difference":
            for cell in window.grid.cells[:2]:
                cell.diff.click()
    elif what == "context":
        window.toggle_context()
    elif what == "xface":
        window.toggle_xface()
    elif what == "results":
        window.show_results()
    elif what == "player":
        window.play()
        window.play()  # paused at once: the frames render, then the scrubber goes mid-onset
        window.playback.seek(window.playback.player.timing.apex_frame // 2)
    elif what in ("editor", "difference", "revision"):
        _correct_the_jaw(window)
        if what == "difference":
            window.editor.difference.setChecked(True)
        elif what == "revision":
            window.editor.save()  # stored: the review shows the revision and its lineage
            window.tabs.setCurrentWidget(window.review)


def _correct_the_jaw(window: MainWindow) -> None:
    """The editor on the sample on screen, open_jaw opened further, side by side."""
    window.correct()
    editor = window.editor.editor
    if editor is None:
        return
    fap = 3 if 3 in editor.ranges else sorted(editor.ranges)[0]
    lo, hi = editor.ranges[fap]
    editor.set_range(fap, lo, hi + 250)
    if editor.edits_values:
        editor.set_value(fap, hi + 200)  # the jaw opens further on screen
    editor.set_reason("the mouth should open wider")
    window.editor.open(editor, window.controller.display.view, window.controller.display.main_size,
                       window.editor.still)
    window.editor.side.setChecked(True)


def wait_settled(window: MainWindow, then: Callable[[], object], interval_ms: int = 100) -> None:
    """Call ``then`` once every face on screen (and the player's frames) is rendered."""
    from PySide6.QtCore import QTimer

    def poll() -> None:
        player = window.playback.player
        if window.settled() and (not player.active or player.all_ready):
            QTimer.singleShot(200, then)
        else:
            QTimer.singleShot(interval_ms, poll)
    poll()


if __name__ == "__main__":
    sys.exit(main())
