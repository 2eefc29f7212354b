"""``fapreview study export-web ID -o DIR``: the study as a folder that runs in a browser from
disk and uploads unchanged to JATOS or Pavlovia.

``index.html`` (the consent and instructions as editable ``<template>`` blocks), ``study.js`` (the
choices, and per trial its token, stimulus and sealed word: :mod:`.draw`), ``experiment.js`` and
``hosting.js`` (fapreview's), ``style.css``, ``jspsych/`` (jsPsych 8 and the three plugins it
uses, copied from the npm packages ``tools/setup.sh`` installs, with a notice of their licence),
``stimuli/`` (each face's still or clip, named by the digest of its bytes), and
``fapreview-bundle.json`` (what the bundle was made from, for the lab; nothing in it names an item
or a word). The page loads nothing from elsewhere: every script and picture is a file of the
folder, so ``file://`` runs it with the network off.

This layer draws no face: the caller renders each trial's stimulus and hands the bytes in.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from ....core.datafile import dumps
from ..protocol import StudyError
from ..records import Study
from .draw import FORMAT, FORMAT_VERSION, seal, study_digest, token

#: The environment variable naming a node_modules folder that holds jsPsych 8.
NODE_MODULES_ENV = "FAPREVIEW_NODE_MODULES"
#: Bundle path -> path inside node_modules: jsPsych and the plugins the page uses.
JSPSYCH_FILES: Mapping[str, str] = {
    "jspsych/jspsych.js": "jspsych/dist/index.browser.min.js",
    "jspsych/jspsych.css": "jspsych/css/jspsych.css",
    "jspsych/plugin-html-keyboard-response.js":
        "@jspsych/plugin-html-keyboard-response/dist/index.browser.min.js",
    "jspsych/plugin-html-button-response.js":
        "@jspsych/plugin-html-button-response/dist/index.browser.min.js",
    "jspsych/plugin-instructions.js": "@jspsych/plugin-instructions/dist/index.browser.min.js",
}
_PACKAGES = ("jspsych", "@jspsych/plugin-html-keyboard-response",
             "@jspsych/plugin-html-button-response", "@jspsych/plugin-instructions")
#: The scripts of index.html, in the order they load.
SCRIPTS = ("jspsych/jspsych.js", "jspsych/plugin-html-keyboard-response.js",
           "jspsych/plugin-html-button-response.js", "jspsych/plugin-instructions.js",
           "study.js", "hosting.js", "experiment.js")
TEMPLATES = ("consent.html", "instructions.html")
DEFAULT_TITLE = "A face perception study"


@dataclass(frozen=True)
class Stimulus:
    """A trial's face as shown: ``.png`` (a still) or ``.mp4`` (the clip), and its bytes."""

    suffix: str
    data: bytes

    @property
    def name(self) -> str:
        """Named by its digest: nothing in a file name tells what the face is meant to show."""
        return f"stimuli/{hashlib.sha256(self.data).hexdigest()[:20]}{self.suffix}"


def find_node_modules(given: str | os.PathLike[str] | None = None) -> Path:
    """The node_modules folder holding jsPsych 8: ``given``, else ``$FAPREVIEW_NODE_MODULES``, else
    the checkout's ``tools/npm/node_modules`` (which ``tools/setup.sh`` fills with ``npm ci``)."""
    if given is not None:
        where = Path(given)
    elif os.environ.get(NODE_MODULES_ENV):
        where = Path(os.environ[NODE_MODULES_ENV])
    else:
        where = Path(__file__).resolve().parents[4] / "tools" / "npm" / "node_modules"
    missing = [p for p in JSPSYCH_FILES.values() if not (where / p).is_file()]
    if missing:
        raise StudyError(f"jsPsych 8 is not installed in {where} (no {missing[0]}): run `npm ci` in "
                         f"tools/npm (tools/setup.sh does), or name a node_modules folder with "
                         f"--node-modules or ${NODE_MODULES_ENV}")
    return where


def read_templates(folder: str | os.PathLike[str] | None) -> dict[str, str]:
    """The consent and instructions templates: the packaged ones, each replaced by the file of the
    same name in ``folder`` when there is one."""
    out = {name: _asset(name) for name in TEMPLATES}
    if folder is not None:
        where = Path(folder)
        if not where.is_dir():
            raise StudyError(f"--templates {where} is not a folder (it holds consent.html and/or "
                             "instructions.html)")
        for name in TEMPLATES:
            if (where / name).is_file():
                out[name] = (where / name).read_text("utf-8")
    return out


def _asset(name: str) -> str:
    return resources.files("fapreview.review.study.web").joinpath("assets", name).read_text("utf-8")


def attention_choice(study: Study) -> str:
    """The choice the attention check asks for, fixed by the study's seed: never an item's word
    (the check must not prime one), so one of the rest ("neutral" and "none of these" are always
    there)."""
    words = {t.intended for t in study.items}
    others = [c for c in study.choices if c not in words]
    return others[study.seed % len(others)]


def build_bundle(study: Study, stimuli: Mapping[int, Stimulus], node_modules: Path, key: str, *,
                 templates: Mapping[str, str] | None = None, responses: str = "keys",
                 title: str = DEFAULT_TITLE) -> dict[str, bytes]:
    """File path -> bytes of the whole bundle. ``stimuli``: trial number -> its face;
    ``key``: the sealing key (random per export, made by the caller)."""
    if responses not in ("keys", "buttons"):
        raise StudyError(f"the answers are given by keys or buttons, not {responses!r}")
    missing = [t.number for t in study.trials if t.number not in stimuli]
    if missing:
        raise StudyError(f"study {study.id}'s bundle lacks the faces of trials {missing}")
    digest = study_digest(study)
    files = {s.name: s.data for s in stimuli.values()}
    files.update({path: (node_modules / source).read_bytes() for path, source in JSPSYCH_FILES.items()})
    files["jspsych/NOTICE.txt"] = _notice(node_modules).encode("utf-8")
    trials = [{"token": token(digest, t.number), "stimulus": stimuli[t.number].name,
               "sealed": seal(key, token(digest, t.number), t.kind, t.word)}
              for t in study.trials]
    data = {"format": FORMAT, "version": FORMAT_VERSION, "study": digest, "key": key,
            "mode": study.settings.mode, "responses": responses, "choices": list(study.choices),
            "attention": attention_choice(study), "trials": trials}
    files["study.js"] = ("/* Made by fapreview study export-web: the study, as the page reads it. */\n"
                         f"window.FAPREVIEW_STUDY = {dumps(data, None)};\n").encode()
    for name in ("experiment.js", "hosting.js", "style.css"):
        files[name] = _asset(name).encode("utf-8")
    shown = dict(templates or read_templates(None))
    scripts = "\n".join(f'<script src="{s}"></script>' for s in SCRIPTS)
    page = (_asset("index.html").replace("{{TITLE}}", _escape(title)).replace("{{SCRIPTS}}", scripts)
            .replace("{{CONSENT}}", shown["consent.html"].strip())
            .replace("{{INSTRUCTIONS}}", shown["instructions.html"].strip()))
    files["index.html"] = page.encode("utf-8")
    files["fapreview-bundle.json"] = dumps({
        "format": FORMAT, "version": FORMAT_VERSION, "study_id": study.id, "study": digest,
        "trials": len(study.trials), "mode": study.settings.mode, "responses": responses,
        "jspsych": _versions(node_modules),
        "import": f"fapreview study import {study.id} DATA_FILE..."}).encode("utf-8")
    return files


def _escape(text: str) -> str:
    import html

    return html.escape(text)


def _versions(node_modules: Path) -> dict[str, str]:
    return {name: json.loads((node_modules / name / "package.json").read_text("utf-8"))["version"]
            for name in _PACKAGES}


def _notice(node_modules: Path) -> str:
    lines = ["The files of this folder are copies of these npm packages' browser builds:", ""]
    for name in _PACKAGES:
        meta = json.loads((node_modules / name / "package.json").read_text("utf-8"))
        author = meta.get("author")
        author = author.get("name") if isinstance(author, dict) else author
        lines.append(f"{name} {meta['version']}: licence {meta.get('license', 'see the package')}"
                     + (f", by {author}" if author else "") + (f"; {meta['homepage']}"
                                                               if meta.get("homepage") else ""))
    return "\n".join(lines) + "\n"
