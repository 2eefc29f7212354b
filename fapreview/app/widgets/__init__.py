"""The Qt widgets: they display the model's state and forward input to it, and never reach the
store or the face (those come through the model's ports)."""

from .none_refs import keep_none_alive

keep_none_alive()  # before any Qt call: see none_refs (a PySide6 6.12 bug on CPython 3.11)
