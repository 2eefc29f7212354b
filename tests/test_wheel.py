"""The wheel works on its own: built from the sdist, installed into a fresh virtual environment,
and used from a folder far from any checkout, it renders, generates, reviews and exports.

Why a fresh environment: the project's own ``.venv`` holds an editable install that reads the
checkout in place, so it cannot tell whether the wheel carries everything (the head asset above
all). The fresh environment gets its dependencies without downloading anything through a ``.pth``
line naming the project's site-packages: a folder named in a ``.pth`` file is put on ``sys.path``
but its own ``.pth`` files are not run, so the editable install stays invisible.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import zipfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
#: Folders and files of a working tree that a clone does not have.
NOT_IN_A_CLONE = (".git", ".venv", "build", "dist", "*.egg-info", "__pycache__", ".pytest_cache",
                  ".hypothesis", ".import_linter_cache", "*.sqlite3*", "out", ".bench",
                  "node_modules", ".mypy_cache", ".ruff_cache", ".grimp_cache")

pytestmark = [pytest.mark.slow, pytest.mark.render]


def run(cmd: list[str], cwd: Path, env: dict[str, str] | None = None, timeout: int = 300
        ) -> subprocess.CompletedProcess:
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, f"{' '.join(map(str, cmd))} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc


def clean_copy(dest: Path) -> Path:
    """The checkout as a clone would have it, so that the sdist is built from tracked files only
    (setuptools would otherwise also pick up a stale egg-info's file list)."""
    shutil.copytree(ROOT, dest, ignore=shutil.ignore_patterns(*NOT_IN_A_CLONE))
    return dest


def plain_env(tmp: Path, venv: Path) -> dict[str, str]:
    """The environment of someone who installed the wheel: nothing points at the checkout."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("FAPREVIEW_MESH", "FAPREVIEW_DB", "FAPREVIEW_REVIEWER", "PYTHONPATH", "PYTHONHOME",
                        "VIRTUAL_ENV")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["XDG_DATA_HOME"] = str(tmp / "xdg")
    return env


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(fresh venv, work folder outside the checkout, environment) with the wheel installed."""
    tmp = tmp_path_factory.mktemp("wheel")
    dist = tmp / "dist"
    source = clean_copy(tmp / "checkout")
    build = [sys.executable, "-m", "build", "--no-isolation", "--outdir", str(dist)]
    run([*build, "--sdist", str(source)], cwd=tmp)
    (sdist,) = dist.glob("fapreview-*.tar.gz")
    with tarfile.open(sdist) as tf:
        names = tf.getnames()
        # filter= came in 3.11.4 (Debian 12 has 3.11.2); the sdist is our own, just built
        if hasattr(tarfile, "data_filter"):
            tf.extractall(tmp / "unpacked", filter="data")
        else:
            tf.extractall(tmp / "unpacked")
    assert any(n.endswith("meshes/makehuman/head.npz") for n in names), "the sdist has no head asset"
    (unpacked,) = (tmp / "unpacked").iterdir()
    run([*build, "--wheel", str(unpacked)], cwd=tmp)
    (wheel,) = dist.glob("fapreview-*.whl")
    with zipfile.ZipFile(wheel) as zf:
        inside = set(zf.namelist())
    for name in ("head.npz", "feature_points.json", "eye_texture.png"):
        assert f"fapreview/face/assets/makehuman/{name}" in inside, name

    venv = tmp / "venv"
    run([sys.executable, "-m", "venv", str(venv)], cwd=tmp)
    python = venv / "bin" / "python"
    run([str(python), "-m", "pip", "install", "--no-deps", "--no-index", "--disable-pip-version-check",
         "-q", str(wheel)], cwd=tmp)
    purelib = run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                  cwd=tmp).stdout.strip()
    (Path(purelib) / "fapreview_test_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    work = tmp / "work"
    work.mkdir()
    return venv, work, plain_env(tmp, venv)


def test_the_installed_package_is_the_wheel_and_carries_its_head(installed):
    venv, work, env = installed
    code = "import fapreview, fapreview.face.mesh as m; print(fapreview.__file__); print(m.DEFAULT_MESH_DIR)"
    package, head = run([str(venv / "bin" / "python"), "-c", code], cwd=work, env=env).stdout.split("\n")[:2]
    assert Path(package).is_relative_to(venv), package
    assert Path(head).is_relative_to(venv) and (Path(head) / "head.npz").is_file(), head
    assert not work.resolve().is_relative_to(ROOT)


def test_render_from_the_wheel_draws_a_face(installed):
    from PIL import Image

    from fapreview.face.render import BACKGROUND

    venv, work, env = installed
    run(["fapreview", "render", "depressed", "-o", "x.png"], cwd=work, env=env)
    image = np.asarray(Image.open(work / "x.png").convert("RGB")).astype(int)
    assert image.shape == (512, 512, 3)
    background = np.round(np.array(BACKGROUND) * 255)
    centre = image[224:288, 224:288]
    differs = np.abs(centre - background).max(axis=2) > 30
    assert differs.mean() > 0.95  # the middle of the face, not the backdrop
    corner = image[:16, :16]
    assert np.abs(corner - background).max() <= 2  # ... and the backdrop round it


def test_generate_from_the_wheel(installed):
    venv, work, env = installed
    out = run(["fapreview", "generate", "depressed"], cwd=work, env=env).stdout
    assert "candidate fear0+sadness0" in out and "open_jaw" in out


def test_review_and_export_from_the_wheel(installed):
    venv, work, env = installed
    db = ["--db", str(work / "reviews.sqlite3"), "--reviewer", "tester"]
    added = run(["fapreview", "review", "add", "depressed", "--samples", "2", *db], cwd=work, env=env).stdout
    assert "4 candidates stored" in added
    run(["fapreview", "review", "approve", "1", "-m", "convincing", *db], cwd=work, env=env)
    run(["fapreview", "review", "approve", "1/1", *db], cwd=work, env=env)
    run(["fapreview", "export", "-o", str(work / "approved"), *db], cwd=work, env=env)
    written = sorted(p.name for p in (work / "approved").iterdir())
    assert "profiles.json" in written and "summary.csv" in written
    assert any(name.endswith(".fap") for name in written), written
