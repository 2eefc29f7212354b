"""jsPsych's data from the web bundle, read back as runs of pseudonymous participants and checked
against the study: ``fapreview study import ID FILE...``.

A file is jsPsych's JSON (``jsPsych.data.get().json()``: one array of rows; several arrays one
after another, as a host's export of several results may hold, are read too) or its CSV
(``.csv()``: one row per trial, a header of every column). Every row carries the run's
``fap_*`` properties. A run is taken only whole and only as the page made it: every face once in
the blind phase (label, intensity 1-5, confidence 1-5), the attention check, every item once in
the informed phase (similarity 1-7), in the orders its recorded seed draws (:mod:`.draw`), each
answer the choice its key or button names. Anything else is refused with one line that names the
file and what is wrong; a run that failed the attention check is read (and kept apart by the
store), never counted.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import re
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ....core.datafile import dumps
from ..protocol import StudyError
from ..records import RATINGS, Phase, Study
from .bundle import attention_choice
from .draw import FORMAT, FORMAT_VERSION, orders, study_digest, token

_PARTICIPANT = re.compile(r"^p-[0-9a-f]{12}$")
_RUN = re.compile(r"^[0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}$")
_KEYS = ("1", "2", "3", "4", "5", "6", "7", "8", "9", "0")


class DataError(StudyError):
    """A data file that cannot be imported; the message names the file and says why."""


@dataclass(frozen=True)
class RunAnswer:
    """One answer of a run, as the store keeps it."""

    number: int
    phase: Phase
    label: str | None
    intensity: int | None
    confidence: int | None
    similarity: int | None
    seconds: float | None


@dataclass(frozen=True)
class ParsedRun:
    """One participant's whole run, checked against the study."""

    participant: str
    run: str
    bundle: str
    seed: int
    blind: tuple[int, ...]
    informed: tuple[int, ...]
    attention: str
    answers: tuple[RunAnswer, ...]
    source: str

    @property
    def digest(self) -> str:
        """SHA-256 of what the run says (the same from its JSON and its CSV)."""
        body = [self.participant, self.run, self.bundle, self.seed, self.attention,
                [[a.number, a.phase, a.label, a.intensity, a.confidence, a.similarity,
                  None if a.seconds is None else round(a.seconds, 6)] for a in self.answers]]
        return hashlib.sha256(dumps(body, None).encode("utf-8")).hexdigest()


def read_rows(path: Path) -> tuple[list[dict[str, Any]], str]:
    """The rows of a jsPsych data file and its format ("json" or "csv")."""
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise DataError(f"{path.name}: not jsPsych data (not UTF-8 text)") from None
    stripped = text.lstrip()
    if not stripped:
        raise DataError(f"{path.name}: empty, not jsPsych data")
    if stripped[0] in "[{":
        return _json_rows(path.name, stripped), "json"
    return _csv_rows(path.name, text), "csv"


def _json_rows(name: str, text: str) -> list[dict[str, Any]]:
    decoder = json.JSONDecoder()
    rows: list[dict[str, Any]] = []
    at = 0
    while at < len(text):
        try:
            value, at = decoder.raw_decode(text, at)
        except json.JSONDecodeError as err:
            raise DataError(f"{name}: not whole jsPsych JSON ({err.msg}; line {err.lineno}, "
                            f"column {err.colno}): truncated or damaged; nothing was imported") from None
        values = value if isinstance(value, list) else [value]
        if not all(isinstance(v, dict) for v in values):
            raise DataError(f"{name}: JSON that is not jsPsych's data (an array of trial rows)")
        rows += values
        while at < len(text) and text[at] in " \t\r\n,":
            at += 1
    return rows


def _csv_rows(name: str, text: str) -> list[dict[str, Any]]:
    reader = csv.DictReader(io.StringIO(text, newline=""), restkey="\0extra")
    rows = []
    try:
        for i, row in enumerate(reader, start=2):
            if "\0extra" in row or any(v is None for v in row.values()):
                raise DataError(f"{name}: line {i} of the CSV has not the header's "
                                f"{len(reader.fieldnames or [])} columns: truncated or damaged; "
                                "nothing was imported")
            rows.append({k: _csv_value(v) for k, v in row.items()})
    except csv.Error as err:
        raise DataError(f"{name}: not jsPsych CSV ({err}); nothing was imported") from None
    if not rows or "fap_study" not in (reader.fieldnames or []):
        raise DataError(f"{name}: not the data of a fapreview web study (no fap_study column)")
    return rows


def _csv_value(text: str) -> Any:
    """A CSV cell as jsPsych's JSON would hold it: numbers as numbers, empty as None."""
    if text == "":
        return None
    if re.fullmatch(r"-?\d+", text):
        return int(text)
    if re.fullmatch(r"-?\d*\.\d+(e-?\d+)?", text):
        return float(text)
    return text


def parse_runs(path: Path, study: Study, others: Mapping[str, int]) -> list[ParsedRun]:
    """Every run in the file at ``path``, checked against ``study``; ``others``: digest -> id of
    the store's other studies (to say whose bundle a file came from)."""
    rows, kind = read_rows(path)
    if not rows or any(not isinstance(r.get("fap_study"), str) for r in rows):
        raise DataError(f"{path.name}: not the data of a fapreview web study (rows without "
                        "fap_study)")
    runs: dict[str, list[dict[str, Any]]] = {}
    for row in rows:
        runs.setdefault(str(row.get("fap_run")), []).append(row)
    return [_run(path.name, kind, study, others, run_rows) for run_rows in runs.values()]


def _run(name: str, kind: str, study: Study, others: Mapping[str, int],
         rows: list[dict[str, Any]]) -> ParsedRun:
    head = rows[0]
    digest = study_digest(study)
    if head["fap_study"] != digest:
        whose = others.get(head["fap_study"])
        raise DataError(f"{name}: data of {'study ' + str(whose) if whose else 'another study'}'s "
                        f"bundle (digest {head['fap_study'][:12]}), not study {study.id}'s "
                        f"({digest[:12]}); nothing was imported")
    if head.get("fap_format") != FORMAT or head.get("fap_version") != FORMAT_VERSION:
        raise DataError(f"{name}: made by another version of the web bundle "
                        f"({head.get('fap_format')} {head.get('fap_version')})")
    participant, run, seed = head.get("fap_participant"), head.get("fap_run"), head.get("fap_seed")
    if not (isinstance(participant, str) and _PARTICIPANT.match(participant)
            and isinstance(run, str) and _RUN.match(run) and isinstance(seed, int)
            and not isinstance(seed, bool) and 0 <= seed < 2**32):
        raise DataError(f"{name}: its participant, run or seed is not as the page draws them "
                        f"({participant!r}, {run!r}, {seed!r})")
    if any(r.get(k) != head.get(k) for r in rows for k in ("fap_participant", "fap_seed")):
        raise DataError(f"{name}: run {run} mixes rows of several participants or seeds")
    where = f"{name}: run {run}"
    consent = [r for r in rows if r.get("fap_phase") == "consent"]
    if not consent or consent[0].get("response") != 0:
        raise DataError(f"{where} has no consent given: nothing to import")
    answers, attention, blind, informed = _answers(where, study, digest, rows)
    drawn_blind, drawn_attention, drawn_informed = orders(
        seed, [t.number for t in study.trials], [t.number for t in study.items])
    if (blind, informed) != (drawn_blind, drawn_informed) or attention[0] != drawn_attention:
        raise DataError(f"{where}: its faces are not in the orders its seed draws (edited or "
                        "reordered data?); nothing was imported")
    passed = attention[1] == attention_choice(study)
    return ParsedRun(participant, run, digest, seed, tuple(blind), tuple(informed),
                     "passed" if passed else "failed", tuple(answers), f"{name} ({kind})")


def _answers(where: str, study: Study, digest: str, rows: list[dict[str, Any]]
             ) -> tuple[list[RunAnswer], tuple[int, str], list[int], list[int]]:
    """The run's answers, the attention check's (place, answer), and the orders shown."""
    numbers = {token(digest, t.number): t.number for t in study.trials}
    items = {t.number for t in study.items}
    answers: list[RunAnswer] = []
    blind: list[int] = []
    informed: list[int] = []
    attention: tuple[int, str] | None = None
    steps = iter([r for r in rows if r.get("fap_phase") in ("blind", "attention", "informed")])
    for row in steps:
        phase = row.get("fap_phase")
        if phase == "attention":
            attention = (len(blind), _label(where, study, row))
            continue
        number = numbers.get(str(row.get("fap_trial")))
        if number is None:
            raise DataError(f"{where} answers an item that study {study.id} does not have "
                            f"(token {row.get('fap_trial')!r}); nothing was imported")
        if phase == "blind":
            blind.append(number)
            answers.append(_blind(where, study, number, row, steps))
        else:
            if number not in items:
                raise DataError(f"{where} gives a similarity to a control (item {number})")
            informed.append(number)
            similarity = _rating(where, "similarity", row)
            answers.append(RunAnswer(number, "informed", None, None, None, similarity,
                                     _seconds(where, [row])))
    _complete(where, study, blind, informed, items, attention)
    assert attention is not None
    return answers, attention, blind, informed


def _blind(where: str, study: Study, number: int, label_row: dict[str, Any],
           steps: Iterator[dict[str, Any]]) -> RunAnswer:
    parts = [label_row, next(steps, {}), next(steps, {})]
    if [p.get("fap_part") for p in parts] != ["label", "intensity", "confidence"] or any(
            p.get("fap_trial") != label_row.get("fap_trial") for p in parts):
        raise DataError(f"{where}: the blind answer to item {number} is not a label, an "
                        "intensity and a confidence in a row; nothing was imported")
    return RunAnswer(number, "blind", _label(where, study, parts[0]),
                     _rating(where, "intensity", parts[1]), _rating(where, "confidence", parts[2]),
                     None, _seconds(where, parts))


def _key_index(row: dict[str, Any]) -> int | None:
    """Which choice the row's key or button picked (its place in the list shown)."""
    response = row.get("response")
    if row.get("fap_responses") == "buttons":
        return response if isinstance(response, int) and not isinstance(response, bool) else None
    text = str(response).lower()
    return _KEYS.index(text) if text in _KEYS else None


def _label(where: str, study: Study, row: dict[str, Any]) -> str:
    value = row.get("fap_value")
    if value not in study.choices:
        raise DataError(f"{where}: the label {value!r} is not in study {study.id}'s choice list; "
                        "nothing was imported")
    index = _key_index(row)
    if index is None or index >= len(study.choices) or study.choices[index] != value:
        raise DataError(f"{where}: the key or button {row.get('response')!r} does not pick the "
                        f"label {value!r} (edited data?); nothing was imported")
    return str(value)


def _rating(where: str, name: str, row: dict[str, Any]) -> int:
    lo, hi = RATINGS[name]
    value = row.get("fap_value")
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise DataError(f"{where}: {name} {value!r} is impossible (a whole number {lo}-{hi}); "
                        "nothing was imported")
    if _key_index(row) != value - 1:
        raise DataError(f"{where}: the key or button {row.get('response')!r} does not give the "
                        f"{name} {value} (edited data?); nothing was imported")
    return value


def _seconds(where: str, parts: Sequence[dict[str, Any]]) -> float:
    times: list[float] = []
    for part in parts:
        t = part.get("rt")
        if isinstance(t, bool) or not isinstance(t, (int, float)) or t < 0:
            raise DataError(f"{where}: a response time is missing or negative ({t!r})")
        times.append(float(t))
    return round(sum(times) / 1000, 6)


def _complete(where: str, study: Study, blind: list[int], informed: list[int], items: set[int],
              attention: tuple[int, str] | None) -> None:
    every = sorted(t.number for t in study.trials)
    if sorted(blind) != every or sorted(informed) != sorted(items) or attention is None:
        raise DataError(f"{where} is not whole: {len(set(blind))} of {len(every)} faces answered "
                        f"blind, {len(set(informed))} of {len(items)} informed, the attention "
                        f"check {'answered' if attention else 'not answered'}; nothing was imported")
