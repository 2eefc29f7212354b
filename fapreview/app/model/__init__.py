"""The app's state and decisions without Qt: what is current, what the keys do, what to render and
in which order, what the compare grid pages through and what the header says.

It imports neither PySide6 nor the store nor the face (only :mod:`fapreview.core`), so that it is
tested with Qt absent and the widgets stay display only.
"""
