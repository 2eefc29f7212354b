"""The expert review app: generate, judge, compare Gaussian samples, export.

Three rooms, so that what needs Qt is obvious and fenced (``[tool.importlinter]`` in pyproject.toml):
``model`` holds every decision and imports no Qt, no store and no face; ``adapters`` turn the store
and the render service into the model's ports; ``widgets`` only display the model and forward
input to it. :mod:`fapreview.app.main` composes them.
"""
