"""``report.html``: the study's results as a page, the lab panel and the online raters side by side
(per face, with its thumbnail and its word, the share of each group that recognised it with
Wilson's 95 % interval; agreement within each group), then each group's raters. An open study's
page says "interim" in its title, its heading and a banner: the numbers may still change."""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
from typing import Any

from .plots import FIGURES, GROUP_FIGURE
from .records import OnlineRun, Study
from .report_files import number
from .report_parts import Part, where
from .results import Coefficient, TrialResult

STYLE = ("body{font-family:sans-serif;max-width:1200px;margin:auto}table{border-collapse:collapse;"
         "font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px;vertical-align:middle}"
         ".interim{background:#fff3cd;border:2px solid #e0a800;padding:8px;font-weight:bold}"
         "img.thumb{width:64px;height:64px;display:block}")


def thumbnail_name(trial_number: int) -> str:
    return f"thumb-{trial_number:03d}.png"


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]], raw: int = -1) -> str:
    """A table; column ``raw`` holds HTML made here (a thumbnail), every other cell is escaped."""
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(
        f"<td>{c if i == raw else html.escape(str(c))}</td>" for i, c in enumerate(row))
        + "</tr>\n" for row in rows)
    return f"<table>\n<tr>{head}</tr>\n{body}</table>\n"


def _rate(t: TrialResult | None) -> tuple[str, str, str]:
    if t is None or t.rate is None:
        return "0", "", ""
    low, high = t.ci95 or (None, None)
    return (str(t.answers), f"{t.recognised}/{t.answers} = {t.rate:.2f}",
            "" if low is None or high is None else f"[{low:.2f}, {high:.2f}]")


def _coefficient(c: Coefficient | None) -> str:
    if c is None or c.estimate is None:
        return "—" if c is None else f"— ({c.why_not})"
    e = c.estimate
    ci = "" if e.low is None else f" [{e.low:.3f}, {e.high:.3f}]"
    return f"{e.value:.3f}{ci}"


def _faces(study: Study, parts: Sequence[Part], thumbnails: Mapping[int, bytes]) -> str:
    by_group = {p.group: {t.trial.number: t for t in (p.results.items + p.results.controls)}
                for p in parts if p.results}
    header = ["item", "face", "shows", "intended", "kind"]
    for p in parts:
        header += [f"{p.group}: answers", f"{p.group}: recognised", f"{p.group}: Wilson 95 %",
                   f"{p.group}: similarity"]
    rows = []
    for trial in sorted(study.trials, key=lambda t: (t.kind != "item", t.number)):
        face = (f'<img class="thumb" src="{thumbnail_name(trial.number)}" '
                f'alt="item {trial.number}">' if trial.number in thumbnails else "")
        row: list[Any] = [trial.number, face, where(trial), trial.intended, trial.kind]
        for p in parts:
            t = by_group.get(p.group, {}).get(trial.number)
            row += [*_rate(t), "" if t is None else number(t.similarity)]
        rows.append(row)
    return _table(header, rows, raw=1)


def _raters(part: Part) -> str:
    assert part.results is not None
    people = [(p.name, p.blind, p.informed, number(p.agreement),
               f"{p.catch_correct}/{p.catch_trials}", number(p.seconds_blind),
               number(p.seconds_informed)) for p in part.results.reviewers]
    title = "Lab panel" if part.group == "lab" else "Online raters (pseudonymous participants)"
    return f"<h2>{title}</h2>\n" + _table(
        ("rater", "blind", "informed", "agreement with the rest", "catch trials",
         "median s (blind)", "median s (informed)"), people)


def page(study: Study, status: str, parts: Sequence[Part], runs: Sequence[OnlineRun],
         figures: bool, thumbnails: Mapping[int, bytes]) -> str:
    s = study
    interim = status == "interim"
    mark = " — INTERIM" if interim else ""
    banner = (f'<p class="interim">INTERIM report: study {s.id} is open, answers may still come '
              f"and change these figures; it is for its lead only until the lead closes it "
              f"(<code>fapreview study close {s.id}</code>).</p>" if interim else
              f"<p>Final report: the study was closed on {html.escape(s.closed.closed)} by "
              f"{html.escape(s.closed.closed_by)}; its answers are final.</p>" if s.closed else "")
    coefficients = sorted({c.name for p in parts if p.results for c in p.results.coefficients})
    agreement = _table(["coefficient"] + [p.group for p in parts], [
        [name] + [_coefficient(None if p.results is None else next(
            (c for c in p.results.coefficients if c.name == name), None)) for p in parts]
        for name in coefficients])
    parts_html = [
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">",
        f"<title>{html.escape(s.name)}: recognition study {s.id}{mark}</title>",
        f"<style>{STYLE}</style></head><body>",
        f"<h1>{html.escape(s.name)} (study {s.id}){mark}</h1>", banner,
        f"<p>{len(s.items)} items and {len(s.controls)} controls, shown as a "
        f"{html.escape(s.settings.mode)}; choices: {html.escape(', '.join(s.choices))}; panel: "
        f"{html.escape(', '.join(s.panel) or 'open')}; seed {s.seed}; made by "
        f"{html.escape(s.created_by)}. Blind phase: the face alone, a label, intensity 1-5, "
        "confidence 1-5; informed phase: the intended word, similarity 1-7. Groups: "
        + html.escape(", ".join(f"{p.group} ({_count(p)})" for p in parts)) + ".</p>",
        "<h2>Agreement within each group</h2>", agreement,
        "<h2>Each face, group by group</h2>", _faces(s, parts, thumbnails),
    ]
    if figures:
        shown = FIGURES + ((GROUP_FIGURE,) if len(parts) > 1 else ())
        parts_html += [f"<h2>{html.escape(title)}</h2>\n<img src=\"{name}\" alt=\"{html.escape(title)}\">"
                       for name, title in shown]
    parts_html += [_raters(p) for p in parts if p.results]
    failed = [r for r in runs if not r.counted]
    if failed:
        parts_html += ["<h2>Online runs kept apart (failed the attention check)</h2>", _table(
            ("participant", "run", "source"), [(r.participant, r.run, r.source) for r in failed])]
    parts_html.append("</body></html>\n")
    return "\n".join(parts_html)


def _count(p: Part) -> str:
    if p.results is None:
        return "no answers yet"
    raters = sum(1 for r in p.results.reviewers if r.blind)
    return f"{raters} rater{'s' if raters != 1 else ''}"
