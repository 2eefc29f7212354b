"""A binary glTF 2.0 container (``.glb``): one JSON chunk, one BIN chunk, written by hand.

Why by hand and not with a library: the file is small and regular (float32 vertex data, uint32
triangles, one PNG), the exact bytes are then fapreview's (the same approved set gives the same
file), and no run-time dependency is added. The Khronos validator checks every file the tests
write. Layout rules kept here (glTF 2.0 specification, sections 3.6 and 4.4): every buffer view
starts on a 4-byte boundary, the JSON chunk is padded with spaces and the BIN chunk with zeros to
4 bytes, POSITION accessors carry their min and max, and an accessor of zeros has no buffer view
(the specification initialises it with zeros), which keeps parts a target does not move free.
"""

from __future__ import annotations

import json
import struct
from typing import Any

import numpy as np

GLB_MAGIC = 0x46546C67  # "glTF"
JSON_CHUNK = 0x4E4F534A  # "JSON"
BIN_CHUNK = 0x004E4942  # "BIN\0"
FLOAT, UNSIGNED_BYTE, UNSIGNED_INT = 5126, 5121, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
_TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}


class GlbBuilder:
    """Accessors and buffer views over one growing binary buffer, then the ``.glb`` bytes."""

    def __init__(self) -> None:
        self.gltf: dict[str, Any] = {"asset": {"version": "2.0"}, "buffers": [], "bufferViews": [],
                                     "accessors": []}
        self._chunks: list[bytes] = []
        self._length = 0

    def view(self, data: bytes, target: int | None = None) -> int:
        """A buffer view over ``data`` (4-byte aligned); its index."""
        pad = (-self._length) % 4
        if pad:
            self._chunks.append(b"\0" * pad)
            self._length += pad
        view: dict[str, Any] = {"buffer": 0, "byteOffset": self._length, "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        self._chunks.append(data)
        self._length += len(data)
        self.gltf["bufferViews"].append(view)
        return len(self.gltf["bufferViews"]) - 1

    def accessor(self, array: np.ndarray, *, target: int | None = ARRAY_BUFFER, bounds: bool = False,
                 normalized: bool = False) -> int:
        """An accessor over a (count, k) array (float32, uint8 or uint32 as given) or a (count,)
        one; ``bounds`` adds min and max (POSITION and animation inputs need them)."""
        a = np.ascontiguousarray(array)
        count = len(a)
        width = 1 if a.ndim == 1 else a.shape[1]
        component = {np.dtype(np.float32): FLOAT, np.dtype(np.uint8): UNSIGNED_BYTE,
                     np.dtype(np.uint32): UNSIGNED_INT}[a.dtype]
        acc: dict[str, Any] = {"bufferView": self.view(a.tobytes(), target), "componentType": component,
                               "count": count, "type": _TYPES[width]}
        if normalized:
            acc["normalized"] = True
        if bounds:
            flat = a.reshape(count, width)
            acc["min"], acc["max"] = _bound(flat.min(0)), _bound(flat.max(0))
        self.gltf["accessors"].append(acc)
        return len(self.gltf["accessors"]) - 1

    def zeros(self, count: int, width: int = 3, bounds: bool = False) -> int:
        """An accessor of ``count`` zero vectors, with no buffer view."""
        acc: dict[str, Any] = {"componentType": FLOAT, "count": count, "type": _TYPES[width]}
        if bounds:
            acc["min"] = acc["max"] = [0.0] * width
        self.gltf["accessors"].append(acc)
        return len(self.gltf["accessors"]) - 1

    def glb(self) -> bytes:
        """The whole file: header, JSON chunk, BIN chunk."""
        binary = b"".join(self._chunks)
        binary += b"\0" * ((-len(binary)) % 4)
        self.gltf["buffers"] = [{"byteLength": len(binary)}]
        text = json.dumps(self.gltf, separators=(",", ":"), sort_keys=True, allow_nan=False,
                          ensure_ascii=False).encode("utf-8")
        text += b" " * ((-len(text)) % 4)
        total = 12 + 8 + len(text) + 8 + len(binary)
        return b"".join([struct.pack("<III", GLB_MAGIC, 2, total), struct.pack("<II", len(text), JSON_CHUNK),
                         text, struct.pack("<II", len(binary), BIN_CHUNK), binary])


def _bound(values: np.ndarray) -> list[float]:
    """Min or max as JSON numbers; float32 data's bounds are the float32 values themselves, so the
    validator's check of them (against the stored floats) holds."""
    return [float(v) if isinstance(v, np.floating) else int(v) for v in values]
