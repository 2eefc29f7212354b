"""The layering rule, checked by machine at run time: each module below is imported in a fresh
process in which the packages it must not need cannot be imported, so an indirect or a lazy import
at module level fails here too (import-linter checks the same statically, ``[tool.importlinter]``
in pyproject.toml, and this file runs it as well).

- the core: no Qt, no OpenGL;
- the review store (and its engine): no Qt, no OpenGL, not the face, its sibling;
- the face's renderer: no Qt, not the store;
- the app's model: no Qt, not the store, not the face (only the core);
- the app's store adapter: no Qt, not the face; its render adapter: no Qt widgets (QtGui only, for
  QImage), not the store; its widgets: not the store, not the face;
- the command line: no Qt;
- the engines' exports (glTF, ARKit, FACS) and the face's glTF writer: no Qt, no OpenGL (the
  glTF writer not the store either); the app's engine adapter: no Qt, no OpenGL.

And the app model's tests pass in a process in which Qt (and OpenGL and the face) can never be
imported, from its first line to its last.
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

BLOCK = """
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if any(name == b or name.startswith(b + '.') for b in {blocked!r}):
            raise ImportError('blocked by the layering test: ' + name)
sys.meta_path.insert(0, Block())
"""

QT = ["PySide6", "shiboken6"]
GL = ["OpenGL", "pyrender", "pyglet", "trimesh"]
#: What the app's model, and its tests, must do without.
QT_ABSENT = QT + GL + ["fapreview.face", "fapreview.app.widgets", "fapreview.app.adapters.render"]


def _run(code: str, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


@pytest.mark.parametrize("module, blocked", [
    ("fapreview.core.generate", QT + GL),
    ("fapreview.core.jsonio", QT + GL),
    ("fapreview.core.fapfile", QT + GL),
    ("fapreview.core.reproduce", QT + GL),
    ("fapreview.core.values", QT + GL),
    ("fapreview.review", QT + GL + ["fapreview.face"]),
    ("fapreview.review.store", QT + GL + ["fapreview.face"]),
    ("fapreview.review.engine.sqlite", QT + GL + ["fapreview.face"]),
    ("fapreview.review.export", QT + GL + ["fapreview.face"]),
    ("fapreview.review.study.report", QT + GL + ["fapreview.face"]),
    ("fapreview.face.render", QT + ["fapreview.review"]),
    ("fapreview.app.model.controller", QT + GL + ["fapreview.review", "fapreview.face"]),
    ("fapreview.app.model.render_queue", QT + GL + ["fapreview.review", "fapreview.face"]),
    ("fapreview.app.model.compare", QT + GL + ["fapreview.review", "fapreview.face"]),
    ("fapreview.app.model.request_choices", QT + GL + ["fapreview.review", "fapreview.face"]),
    ("fapreview.app.model.study_session", QT + GL + ["fapreview.review", "fapreview.face"]),
    ("fapreview.app.adapters.store", QT + GL + ["fapreview.face"]),
    ("fapreview.app.adapters.study_store", QT + GL + ["fapreview.face"]),
    ("fapreview.app.adapters.render", ["PySide6.QtWidgets", "fapreview.review"]),
    ("fapreview.app.widgets.window", GL + ["fapreview.review", "fapreview.face"]),
    ("fapreview.cli.main", QT),
    ("fapreview.face.gltf", QT + GL + ["fapreview.review"]),
    ("fapreview.engines.export", QT + GL),
    ("fapreview.engines.convert", QT + GL),
    ("fapreview.app.adapters.engines", QT + GL),
])
def test_imports_without_forbidden_packages(module, blocked):
    proc = _run(BLOCK.format(blocked=tuple(blocked)) + f"import {module}\n")
    assert proc.returncode == 0, proc.stderr


def test_app_model_tests_pass_with_qt_absent():
    code = BLOCK.format(blocked=tuple(QT_ABSENT)) + (
        "import pytest\n"
        "status = pytest.main(['-p', 'no:pytest-qt', '-p', 'no:cacheprovider', '-q', '-rs',\n"
        "                      'tests/app/model'])\n"
        "loaded = [m for m in sys.modules if m.split('.')[0] in ('PySide6', 'shiboken6')]\n"
        "assert not loaded, loaded\n"
        "sys.exit(status)\n")
    proc = _run(code, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    summary = proc.stdout.strip().splitlines()[-1]
    assert re.match(r"\d+ passed", summary), proc.stdout
    assert not re.search(r"failed|error|skipped|xfail|xpass|deselected", summary), proc.stdout


def test_import_linter_contracts_hold():
    lint = [sys.executable, "-c", "import sys; from importlinter.cli import lint_imports_command; "
            "sys.exit(lint_imports_command())"]
    proc = subprocess.run(lint, capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr
