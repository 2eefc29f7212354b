"""Approved expressions in today's engines: glTF 2.0 (three.js, Blender, Unity, Unreal), ARKit's
52 blendshapes with a Live Link Face take, and FACS action units.

Between the store and the face on one side and the command line and the app on the other: the
review store (which may not import the face) says what is approved, the face deforms it, the
core maps it to ARKit and FACS; this package composes them (``export``) and does the same for a
single ``.fap`` file, candidates file or profile set outside any store (``convert``).
"""
