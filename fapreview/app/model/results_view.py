"""What the Results tab says about a study, in words (the figures are the report's PNGs): the
coefficients with their bootstrap intervals and each face's recognition rate with its Wilson
interval, as ``fapreview study report`` writes them."""

from __future__ import annotations

from .study_ports import StudyListItem, StudyResults


def study_label(item: StudyListItem) -> str:
    return (f"{item.id}: {item.name} ({item.items} items, {item.controls} controls, "
            f"{item.answers} answers)")


def _number(x: float | None) -> str:
    return "—" if x is None else f"{x:.3f}"


def summary_lines(results: StudyResults) -> list[str]:
    """The coefficients, then one line per face (items first, then controls)."""
    info = results.info
    lines = [f"{info.name} (study {info.id}): {results.answers} answers, {info.items} items, "
             f"{info.trials - info.items} controls, shown as a {info.mode}"
             + ("; INTERIM: the study is open, these figures may still change" if results.interim
                else "; final: the study is closed")]
    for c in results.coefficients:
        interval = "" if c.low is None or c.high is None else f" [{c.low:.3f}, {c.high:.3f}]"
        lines.append(f"  {c.name.replace('_', ' ')}: {_number(c.value)}{interval}"
                     + (f" ({c.why_not})" if c.why_not else ""))
    for kind in ("item", "control"):
        for r in (r for r in results.rates if r.kind == kind):
            interval = "" if r.low is None or r.high is None else f" [{r.low:.2f}, {r.high:.2f}]"
            lines.append(f"  {kind} {r.number} ({r.shows}, meant as {r.intended}): recognised "
                         f"{_number(r.rate)}{interval} of {r.answers}")
    return lines
