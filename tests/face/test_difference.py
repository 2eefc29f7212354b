"""The difference heat map (``RenderRequest(mode="difference", values=..., base_values=...)``): the
face of ``values`` coloured by how far its skin is from where ``base_values`` put it. Where the two
sets agree it is the map's "did not move" colour; where an edited FAP acts it is coloured; the
geometry is the face of ``values`` either way."""

from __future__ import annotations

import numpy as np
import pytest

from fapreview.face.errors import RenderRequestError
from fapreview.face.heatmap import STOPS, difference
from fapreview.face.render import RenderRequest
from face_helpers import SIZE, project

pytestmark = pytest.mark.render

#: Brows raised and the jaw open; the base differs only in the jaw (open_jaw 400 -> 100).
EDITED = {3: 400, 31: 200, 32: 200, 33: 200, 34: 200}
BASE = {**EDITED, 3: 100}


def patch(img, centre, r=3):
    c, rr = centre
    return img[rr - r:rr + r + 1, c - r:c + r + 1].reshape(-1, 3).astype(float).mean(0)


@pytest.fixture(scope="module")
def renders(service):
    def render(base):
        return service.render(RenderRequest.of(EDITED, size=SIZE, mode="difference",
                                               base_values=tuple(base.items()))).image
    return render(EDITED), render(BASE)


def test_blank_where_the_two_sets_agree_coloured_where_the_edited_fap_acts(renders, head):
    agree, edited = renders
    chin = project(head, head.point("2.1") + [0, 0.004, 0])
    forehead = project(head, head.point("4.3") + [-0.03, 0.03, -0.005])
    brow = project(head, head.point("4.3") + [0, 0.006, 0])
    for where in (chin, forehead, brow):  # the brows moved in both: no difference there either
        r, _, b = patch(agree, where)
        assert b >= r - 5, where  # the grey-blue of "did not move"
    r, _, b = patch(edited, chin)
    assert r > b + 40  # the jaw is where the two differ: red or yellow
    for where in (forehead, brow):
        assert np.abs(patch(edited, where) - patch(agree, where)).max() <= 2
    # the same pose in both: above the nose's tip (eyes, brows, forehead: out of the jaw's reach)
    # the very same picture, and from the mouth down a different colour
    nose, mouth = project(head, head.point("9.3"))[1], project(head, head.point("2.2"))[1]
    assert np.abs(edited[:nose - 10].astype(int) - agree[:nose - 10].astype(int)).max() <= 2
    below = np.abs(edited[mouth:].astype(int) - agree[mouth:].astype(int)).max(axis=2) > 30
    assert below.sum() > 200


def test_the_difference_of_two_skins_is_per_vertex_distance():
    skin = np.array([[0.0, 0.0, 0.0], [0.001, 0.0, 0.0], [0.0, 0.003, 0.004]])
    assert np.allclose(difference(skin, np.zeros((3, 3))), [0.0, 0.001, 0.005])
    assert STOPS.shape == (4, 3)


def test_base_values_belong_to_the_difference_mode():
    with pytest.raises(RenderRequestError, match="base values are compared only in mode 'difference'"):
        RenderRequest.of({3: 100}, base_values=((3, 50),))
    req = RenderRequest.of({3: 100}, mode="difference", base_values=((3, 50), (19, 0)))
    assert req.base_values == ((3, 50),)  # zeros dropped, as for the values


def test_render_mode_difference_from_the_command_line(tmp_path, capsys, head):
    from PIL import Image

    from fapreview.cli.main import main

    agree, edited = tmp_path / "agree.png", tmp_path / "edited.png"
    values = ",".join(f"{f}:{v}" for f, v in EDITED.items())
    for out, base in ((agree, values), (edited, ",".join(f"{f}:{v}" for f, v in BASE.items()))):
        assert main(["render", "--values", values, "--mode", "difference", "--base", base,
                     "--size", str(SIZE), "-o", str(out)]) == 0
    assert "difference" in capsys.readouterr().out
    chin = project(head, head.point("2.1") + [0, 0.004, 0])
    r, _, b = patch(np.asarray(Image.open(agree).convert("RGB")), chin)
    assert b >= r - 5
    r, _, b = patch(np.asarray(Image.open(edited).convert("RGB")), chin)
    assert r > b + 40
    assert main(["render", "depressed", "--mode", "difference", "--base", "centres", "--size", "64",
                 "-o", str(tmp_path / "c.png")]) == 0
    for argv, said in ((["--values", "3:1", "--mode", "difference"], "compares the face with --base"),
                       (["--values", "3:1", "--base", "3:2"], "--base is used only with --mode difference"),
                       (["--values", "3:1", "--mode", "difference", "--base", "centres"],
                        "--base centres needs a candidate"),
                       (["--values", "3:1", "--mode", "difference", "--base", "3:x"],
                        "--base: 'x' is not an integer")):
        assert main(["render", *argv, "-o", str(tmp_path / "x.png")]) == 2
        assert said in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()
