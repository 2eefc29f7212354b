"""A study as a static jsPsych 8 experiment for online raters, and their data brought home.

``draw`` (the seeded orders and the sealing, the same arithmetic as the page's script),
``bundle`` (``fapreview study export-web``: the folder, jsPsych copied in, stimuli named by
digest), ``data`` (reading jsPsych's JSON and CSV back as runs, each checked against the study),
and ``assets/`` (the page, its script and the editable consent and instructions templates).
"""
