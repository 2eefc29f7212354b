"""fapreview: generate, render, review and export intermediate MPEG-4 facial expressions.

The package is layered: ``core`` (pure numbers and files) <- ``face`` (mesh, deformation,
rendering) <- ``review`` (the SQLite store) <- ``app`` (Qt) and ``cli`` (command line).
Lower layers never import higher ones; ``tests/test_layers.py`` and import-linter check it.
"""

__version__ = "0.1.0"
