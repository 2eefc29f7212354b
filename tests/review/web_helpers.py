"""Helpers of the web study's tests: a participant played in a real headless Chromium (Playwright
driving Debian's ``/usr/bin/chromium``) through an exported bundle opened from disk, with every
request that is not a ``file://`` one blocked and recorded, and the data downloaded as the page
offers them. A module of its own with a name unique in the suite (as review_helpers is)."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

KEYS = ("1", "2", "3", "4", "5", "6", "7", "8", "9", "0")
CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]


def bundle_study(folder: Path) -> dict[str, Any]:
    """``window.FAPREVIEW_STUDY`` of a bundle, as the page reads it."""
    text = (folder / "study.js").read_text("utf-8")
    found = re.search(r"window\.FAPREVIEW_STUDY = (\{.*\});", text)
    assert found is not None
    return dict(json.loads(found[1]))


@dataclass
class Seen:
    """What a played run met: the stimuli of the blind and informed trials in the order shown,
    the words the informed phase showed, every request that was not a file, the page's errors,
    and the page's text at a few points (to check what it did not say)."""

    blind: list[str] = field(default_factory=list)
    informed: list[tuple[str, str]] = field(default_factory=list)
    blocked: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    blind_pages: list[str] = field(default_factory=list)


#: answer(phase, part, stimulus, word) -> the label or the rating to give; phase "attention"
#: asks for the label of the attention check (stimulus None).
Answer = Callable[[str, str, "str | None", "str | None"], "str | int"]


def play(browser: Any, index: Path, answer: Answer, out: Path, *,
         screenshot: Path | None = None, buttons: bool = False) -> tuple[Path, Path, Seen]:
    """Run the bundle at ``index`` as one participant who answers by key presses (or, with
    ``buttons``, by clicks, asked for in the page's address) as ``answer`` says; the JSON and CSV
    it offers at the end saved into ``out``. Every request but a file's is aborted and recorded."""
    seen = Seen()
    study = bundle_study(index.parent)
    context = browser.new_context(accept_downloads=True, viewport={"width": 1100, "height": 900})

    def route(r: Any) -> None:
        if r.request.url.startswith("file://"):
            r.continue_()
        else:
            seen.blocked.append(r.request.url)
            r.abort()

    context.route("**/*", route)
    page = context.new_page()
    page.set_default_timeout(20000)
    page.on("pageerror", lambda e: seen.errors.append(str(e)))
    page.goto(index.as_uri() + ("?responses=buttons" if buttons else ""))
    page.click("#jspsych-html-button-response-btngroup button[data-choice='0']")  # I agree
    while page.query_selector("#jspsych-instructions-next"):
        page.click("#jspsych-instructions-next")
        page.wait_for_timeout(20)
    press = _click(page) if buttons else page.keyboard.press
    while not page.query_selector("#fap-end"):
        _step(page, study, answer, seen, press, screenshot)
    page.wait_for_selector("#fap-download-json")
    files = []
    for kind in ("json", "csv"):
        with page.expect_download() as download:
            page.click(f"#fap-download-{kind}")
        target = out / download.value.suggested_filename
        download.value.save_as(target)
        files.append(target)
    context.close()
    return files[0], files[1], seen


def _click(page: Any) -> Callable[[str], None]:
    """A press of key K as a click on the K-th button (1-9, then 0 for the tenth)."""
    def click(key: str) -> None:
        page.click(f"#jspsych-html-button-response-btngroup button[data-choice='{KEYS.index(key)}']")
    return click


def _step(page: Any, study: dict[str, Any], answer: Answer, seen: Seen,
          press: Callable[[str], None], screenshot: Path | None = None) -> None:
    """Answer what is on screen (one key), then wait for the next screen; ``screenshot``: where
    the third face's question goes."""
    content = page.wait_for_selector("#jspsych-content > *")
    text = page.inner_text("#jspsych-content")
    face = page.query_selector("#jspsych-content .fap-face")
    stimulus = face.get_attribute("src") if face else None
    if "Part 2" in text and page.query_selector("#jspsych-html-button-response-btngroup"):
        page.click("#jspsych-html-button-response-btngroup button[data-choice='0']")
    elif "checks that you are reading" in text:
        press(KEYS[study["choices"].index(answer("attention", "label", None, None))])
    elif "Which emotion" in text:
        seen.blind.append(str(stimulus))
        seen.blind_pages.append(page.content())
        if screenshot is not None and len(seen.blind) == 3:
            page.screenshot(path=str(screenshot))
        press(KEYS[study["choices"].index(answer("blind", "label", stimulus, None))])
    elif "How intense" in text or "How sure" in text:
        part = "intensity" if "How intense" in text else "confidence"
        press(str(answer("blind", part, stimulus, None)))
    elif "It was made to show" in text:
        word = page.inner_text("#jspsych-content .fap-word")
        seen.informed.append((str(stimulus), word))
        press(str(answer("informed", "similarity", stimulus, word)))
    else:
        raise AssertionError(f"an unexpected page: {text[:200]!r}")
    content.wait_for_element_state("hidden")
