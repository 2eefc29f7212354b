"""The one build step pyproject.toml cannot say: the head asset travels in the wheel.

``meshes/makehuman/`` stays at the top of the repository, where ``meshes/build_head.py`` writes it
and a checkout (or an editable install) reads it in place; a wheel has no checkout beside it, so
building one copies the asset into the package as ``fapreview/face/assets/makehuman/``, where
``fapreview.face.mesh`` finds it through ``importlib.resources``. MANIFEST.in puts ``meshes/`` in
the sdist, so a wheel built from the sdist carries the asset too.
"""

from __future__ import annotations

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HEAD_SOURCE = Path("meshes") / "makehuman"
HEAD_TARGET = Path("fapreview") / "face" / "assets" / "makehuman"


class BuildPyWithHead(build_py):
    """``build_py`` that also copies the committed head into the built package."""

    def run(self) -> None:
        super().run()
        if not self.editable_mode:
            for src, dst in self._head_files():
                self.mkpath(str(dst.parent))
                self.copy_file(str(src), str(dst))

    def get_outputs(self, include_bytecode: bool = True) -> list[str]:
        outputs = super().get_outputs(include_bytecode)
        if not self.editable_mode:
            outputs += [str(dst) for _, dst in self._head_files()]
        return outputs

    def _head_files(self) -> list[tuple[Path, Path]]:
        files = sorted(f for f in HEAD_SOURCE.iterdir() if f.is_file())
        if not any(f.name == "head.npz" for f in files):
            raise SystemExit(f"{HEAD_SOURCE}/head.npz is missing: the wheel would have no head")
        return [(f, Path(self.build_lib) / HEAD_TARGET / f.name) for f in files]


setup(cmdclass={"build_py": BuildPyWithHead})
