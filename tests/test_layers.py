"""The layering rule, checked by machine: the core imports neither Qt nor OpenGL, and the
review store no OpenGL, even indirectly (import-linter checks the same statically in make test)."""

import subprocess
import sys

import pytest

BLOCK = """
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in {blocked!r}:
            raise ImportError('blocked by the layering test: ' + name)
sys.meta_path.insert(0, Block())
"""


@pytest.mark.parametrize("module, blocked", [
    ("fapreview.core.generate", ["PySide6", "shiboken6", "OpenGL", "pyrender", "pyglet", "trimesh"]),
    ("fapreview.core.jsonio", ["PySide6", "OpenGL", "pyrender", "pyglet", "trimesh"]),
    ("fapreview.core.fapfile", ["PySide6", "OpenGL", "pyrender", "pyglet", "trimesh"]),
    ("fapreview.core.reproduce", ["PySide6", "OpenGL", "pyrender", "pyglet", "trimesh"]),
    ("fapreview.core.values", ["PySide6", "OpenGL", "pyrender", "pyglet", "trimesh"]),
    ("fapreview.review", ["PySide6", "shiboken6", "OpenGL", "pyrender", "pyglet", "trimesh"]),
    ("fapreview.cli.main", ["PySide6", "shiboken6"]),
])
def test_imports_without_forbidden_packages(module, blocked):
    code = BLOCK.format(blocked=set(blocked)) + f"import {module}\n"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr


def test_import_linter_contracts_hold():
    lint = [sys.executable, "-c", "import sys; from importlinter.cli import lint_imports_command; "
            "sys.exit(lint_imports_command())"]
    proc = subprocess.run(lint, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
