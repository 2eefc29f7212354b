"""``fapreview-app`` / ``python -m fapreview.app``: the expert review window.

Start-up order matters for the time to the first face: the render service (GL context, head) is
started on its own thread first, then Qt and the window are built while it warms up.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence

T0 = time.perf_counter()


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="fapreview-app",
        description="Review candidate facial expressions: generate, judge, compare, export.")
    p.add_argument("--db", metavar="PATH",
                   help="the review database (default: $FAPREVIEW_DB or db/fapreview.sqlite3)")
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
    p.add_argument("--timeout", type=float, default=60.0, metavar="S",
                   help="with --screenshot: how long to wait for the first render (60)")
    p.add_argument("--no-render", action="store_true",
                   help="do not start the renderer (review without pictures)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    from .services import RenderAdapter, StoreAdapter
    render = None if args.no_render else RenderAdapter(args.mesh)  # warms up while Qt starts

    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication, QMessageBox

    from ..core.errors import FapreviewError
    from ..core.lexicon import load_lexicon
    from ..core.library import load_library
    from .controller import ReviewController
    from .errors import ErrorChannel
    from .window import MainWindow

    app = QApplication.instance() or QApplication([sys.argv[0]])
    app.setApplicationName("fapreview")
    errors = ErrorChannel()
    errors.install_hooks()
    try:
        lexicon, library = load_lexicon(args.lexicon), load_library(args.library, args.add_library)
    except FapreviewError as err:
        QMessageBox.critical(None, "fapreview", f"{err}\n\nFix the file or start without it.")
        print(f"fapreview-app: {err}", file=sys.stderr)
        return 2

    store = None
    try:
        store = StoreAdapter.open(args.db)
    except FapreviewError as err:
        errors.report(err, "Cannot open the database")
    reviewer = args.reviewer or ("demo" if args.generate and args.screenshot else None)
    controller = ReviewController(lexicon, library, store)
    window = MainWindow(controller, render, errors, open_store=StoreAdapter.open)
    if reviewer:
        with errors.reporting():
            window._set_reviewer(reviewer)
    window.show()
    if not reviewer and store is not None and not args.screenshot:
        window.choose_reviewer()
    if args.generate:
        def start() -> None:
            with errors.reporting():
                window.form.set_term(args.generate)
                window.generate()
        QTimer.singleShot(0, start)

    status = {"code": 0}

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
        # a short pause after the first render lets the background fill the compare grid, etc.
        window.firstRender.connect(lambda: QTimer.singleShot(300, lambda: grab(True)))
        QTimer.singleShot(int(args.timeout * 1000), lambda: grab(False))
    try:
        app.exec()
    finally:
        window.close()
        if render is not None:
            render.close()
        if controller.store is not None:
            controller.store.close()
    return status["code"]


if __name__ == "__main__":
    sys.exit(main())
