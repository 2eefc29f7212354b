"""Issue #21 (5) for a head folder (``--mesh DIR``): a file of the head that is a named pipe or a
device is named for what it is, before anything opens it (a pipe no longer blocks ``load_head``);
the head's loader is run in a process of its own, so that a hang fails as a timeout."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from fapreview.face.mesh import DEFAULT_MESH_DIR

LOAD = "from fapreview.face.mesh import load_head; import sys; load_head(sys.argv[1])"


@pytest.mark.parametrize("name", ["feature_points.json", "head.npz"])
def test_a_head_file_that_is_a_pipe_is_named(tmp_path, name):
    head = tmp_path / "head"
    shutil.copytree(DEFAULT_MESH_DIR, head)
    (head / name).unlink()
    os.mkfifo(head / name)
    done = subprocess.run([sys.executable, "-c", LOAD, str(head)], capture_output=True,
                          text=True, timeout=60)  # main: waited for a writer (the JSON file)
    assert done.returncode != 0
    assert f"{head / name} is a named pipe (FIFO), not a regular file" in done.stderr


def _bounded() -> None:
    """At most 4 GiB of address space: a reader of /dev/zero fails fast instead of filling the
    machine's memory."""
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (4 * 2**30, 4 * 2**30))


def test_a_head_file_that_is_a_device_is_named(tmp_path):
    head = tmp_path / "head"
    shutil.copytree(DEFAULT_MESH_DIR, head)
    (head / "feature_points.json").unlink()
    (head / "feature_points.json").symlink_to("/dev/zero")
    done = subprocess.run([sys.executable, "-c", LOAD, str(head)], capture_output=True,
                          text=True, timeout=60, preexec_fn=_bounded)  # main: read it for ever
    assert done.returncode != 0
    assert "feature_points.json is a device, not a regular file" in done.stderr
