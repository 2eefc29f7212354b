"""The Qt widgets: they display the model's state and forward input to it, and never reach the
store or the face (those come through the model's ports)."""

from .pyside_none import make_none_immortal

make_none_immortal()  # PySide6 6.12 on Python 3.11 drains None's references: see pyside_none
