"""What a failure says to the person at the window: one line that says what is wrong and, for the
failures we know well, what to do. Qt-free, so that the render queue and the error channel word
a failure the same way."""

from __future__ import annotations

from ...core.errors import FapreviewError

#: What to do about the failures that are not FapreviewErrors but that we know well.
HINTS: tuple[tuple[str, str], ...] = (
    ("EGL", "rendering needs OpenGL on the CPU: install libegl1 libegl-mesa0 libgl1-mesa-dri "
            "(or libosmesa6 and set PYOPENGL_PLATFORM=osmesa)"),
    ("OSMesa", "install libosmesa6, or the EGL packages libegl1 libegl-mesa0 libgl1-mesa-dri"),
    ("database is locked", "another program holds the database; close it, or open another "
                           "database (File > Open database...)"),
)


def message_for(err: BaseException) -> str:
    """The one-line text shown for an error: the message itself for our own errors, the type and
    message plus a hint for the rest (so a bug is still reported, not swallowed)."""
    if isinstance(err, FapreviewError):
        return str(err)
    text = f"{type(err).__name__}: {err}"
    for needle, hint in HINTS:
        if needle.lower() in text.lower():
            return f"{text}\n\nWhat to do: {hint}."
    return text
