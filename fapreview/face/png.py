"""PNG bytes of an RGB image, fast enough for the review loop (a sample's picture goes to the
store's render cache each time it is drawn).

Why not Pillow's encoder: it chooses a filter for every row by trying all five, which costs about
as long as the deflate itself (some 5 ms of its 12 ms for a 512 px face on this project's
machines, ``tools/bench_face.py``). One fixed filter, *Up* (each row less the one above: the flat
background and the smooth skin become runs of zeros), before zlib's fastest level gives files of
the same size in half the time.

The format is the PNG specification's (W3C, *Portable Network Graphics (PNG) Specification*,
3rd ed.; ISO/IEC 15948): the signature, an IHDR chunk (8-bit truecolour, no interlace), one IDAT
chunk of the zlib stream of filtered rows, an IEND chunk, each chunk with its CRC-32 over its type
and data. The tests read every file back with Pillow. No OpenGL here.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: The filter type byte of each row: 2 is *Up* (the first row's "above" is zeros).
_UP = 2


def encode_rgb(image: np.ndarray, level: int = 1) -> bytes:
    """PNG bytes of an (H, W, 3) uint8 array; ``level`` is zlib's (0-9: 1 fastest, 9 smallest)."""
    a = np.asarray(image)
    if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] != 3:
        raise ValueError(f"a PNG is made of an (H, W, 3) uint8 image, not {a.dtype} {a.shape}")
    height, width = a.shape[:2]
    if height == 0 or width == 0:
        raise ValueError(f"a PNG has at least one pixel, not {width} x {height}")
    if not 0 <= level <= 9:
        raise ValueError(f"zlib's compression levels are 0 to 9, not {level}")
    rows = a.reshape(height, width * 3)
    filtered = np.empty((height, 1 + width * 3), np.uint8)
    filtered[:, 0] = _UP
    filtered[0, 1:] = rows[0]
    np.subtract(rows[1:], rows[:-1], out=filtered[1:, 1:])  # modulo 256, as the filter defines
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # depth 8, truecolour
    return b"".join([SIGNATURE, _chunk(b"IHDR", header),
                     _chunk(b"IDAT", zlib.compress(filtered.tobytes(), level)), _chunk(b"IEND", b"")])


def _chunk(kind: bytes, data: bytes) -> bytes:
    return b"".join([struct.pack(">I", len(data)), kind, data,
                     struct.pack(">I", zlib.crc32(data, zlib.crc32(kind)))])
