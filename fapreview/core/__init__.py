"""The pure core: FAPs, FAPU, profiles, the rules, sampling and `.fap`/JSON files.

Nothing here imports Qt or OpenGL, so that every computation can be scripted and tested headless.
"""
