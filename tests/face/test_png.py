"""PNG bytes of an RGB image (``fapreview/face/png.py``): files Pillow reads back pixel for pixel,
as small as Pillow's own at the same level, and a clear error for what is no RGB image."""

from __future__ import annotations

import io
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fapreview.face.png import encode_rgb


def read(png: bytes) -> np.ndarray:
    from PIL import Image

    with Image.open(io.BytesIO(png)) as im:
        im.verify()  # the chunks' CRCs and order
    with Image.open(io.BytesIO(png)) as im:
        assert im.format == "PNG" and im.mode == "RGB"
        return np.asarray(im)


@given(arrays(np.uint8, st.tuples(st.integers(1, 24), st.integers(1, 24), st.just(3))), st.integers(0, 9))
@settings(max_examples=60, deadline=None)
def test_pillow_reads_back_every_pixel(image, level):
    assert np.array_equal(read(encode_rgb(image, level)), image)


def test_the_chunks_are_the_specifications(tmp_path):
    """Signature, IHDR (width, height, 8-bit truecolour), IDAT of rows each led by filter 2 (up),
    IEND: hand-checked on a 2 x 2 image."""
    image = np.array([[[10, 20, 30], [40, 50, 60]], [[15, 20, 25], [0, 255, 60]]], np.uint8)
    png = encode_rgb(image)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert png[8:16] == b"\x00\x00\x00\x0dIHDR" and png[16:29] == bytes([0, 0, 0, 2, 0, 0, 0, 2, 8, 2, 0, 0, 0])
    assert png[29:33] == zlib.crc32(png[12:29]).to_bytes(4, "big")
    assert png[-12:] == b"\x00\x00\x00\x00IEND\xaeB`\x82"
    length = int.from_bytes(png[33:37], "big")
    assert png[37:41] == b"IDAT"
    rows = zlib.decompress(png[41:41 + length])
    # row 0 as it is; row 1 less row 0, modulo 256 (0 - 40 = 216, 255 - 50 = 205)
    assert rows == bytes([2, 10, 20, 30, 40, 50, 60, 2, 5, 0, 251, 216, 205, 0])


def test_a_face_is_as_small_as_pillows(service):
    """A rendered face: no bigger than Pillow's encoding at the same level (its filter per row)
    by more than a tenth, and a quarter of the raw pixels at most."""
    from PIL import Image

    from fapreview.face.render import RenderRequest

    image = service.render(RenderRequest.of({3: 400, 31: 200, 32: 200, 12: 150, 13: 150}, size=256)).image
    ours = encode_rgb(image, 1)
    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="PNG", compress_level=1)
    assert len(ours) <= 1.1 * len(buf.getvalue()) and len(ours) < image.nbytes / 4
    assert np.array_equal(read(ours), image)


@pytest.mark.parametrize("image,level,words", [
    (np.zeros((4, 4, 3), np.float32), 1, "uint8"),
    (np.zeros((4, 4), np.uint8), 1, "(H, W, 3)"),
    (np.zeros((4, 4, 4), np.uint8), 1, "(H, W, 3)"),
    (np.zeros((0, 4, 3), np.uint8), 1, "at least one pixel"),
    (np.zeros((4, 4, 3), np.uint8), 10, "0 to 9"),
])
def test_what_is_no_rgb_image_is_refused(image, level, words):
    with pytest.raises(ValueError, match=words.replace("(", r"\(").replace(")", r"\)")):
        encode_rgb(image, level)
