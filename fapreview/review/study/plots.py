"""The report's figures as PNG bytes (matplotlib, the Agg canvas, no pyplot, so no GUI backend is
ever touched): recognition rates with Wilson intervals, the confusion matrices, the agreement
coefficients with bootstrap intervals and each reviewer's agreement with the rest, the time per
judgement.

Reproducible to the byte: matplotlib's own defaults (whatever a user's ``matplotlibrc`` says), a
fixed size and resolution, and no metadata that changes between runs (the PNG's "Software" entry
names matplotlib's version; it is left out).
"""

from __future__ import annotations

import io
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .records import Study
from .report_parts import Part, where
from .results import Results, TrialResult

DPI = 100
#: (file name, title) of every figure, in the order the report shows them.
FIGURES: tuple[tuple[str, str], ...] = (
    ("recognition.png", "Recognition rate per face (Wilson 95 % interval)"),
    ("confusion.png", "Intended against chosen (blind phase)"),
    ("agreement.png", "Agreement (bootstrap 95 % intervals) and each reviewer against the rest"),
    ("times.png", "Seconds per judgement"),
)
#: The figure of a report with online raters: each face's recognition, group beside group.
GROUP_FIGURE = ("groups.png", "Recognition per face, lab panel and online raters (Wilson 95 %)")


def render_all(results: Results, note: str = "") -> dict[str, bytes]:
    """File name -> PNG bytes of every figure; ``note`` ends each title (" (INTERIM)")."""
    makers: dict[str, Callable[[Any, Results], None]] = {
        "recognition.png": _recognition, "confusion.png": _confusion,
        "agreement.png": _agreement, "times.png": _times}
    return {name: _png(lambda f, n=name: makers[n](f, results), results.study,  # type: ignore[misc]
                       title + note) for name, title in FIGURES}


def render_groups(study: Study, parts: Sequence[Part], note: str = "") -> dict[str, bytes]:
    """``groups.png``: every face's recognition rate in each group, with its Wilson interval."""
    return {GROUP_FIGURE[0]: _png(lambda f: _groups(f, study, parts), study, GROUP_FIGURE[1] + note)}


def _png(draw: Callable[[Any], None], study: Study, title: str) -> bytes:
    import matplotlib.style
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    with matplotlib.style.context("default"):
        figure = Figure(figsize=(10, 5.5), dpi=DPI, layout="constrained")
        FigureCanvasAgg(figure)
        draw(figure)
        figure.suptitle(f"{study.name} (study {study.id}): {title}", fontsize=11)
        buf = io.BytesIO()
        figure.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


_GROUP_COLOURS = {"lab": "#4c72b0", "online": "#dd8452"}


def _groups(figure: Any, study: Study, parts: Sequence[Part]) -> None:
    ax = figure.subplots()
    trials = sorted(study.trials, key=lambda t: (t.kind != "item", t.number))
    y = np.arange(len(trials))
    height = 0.8 / max(1, len(parts))
    for k, part in enumerate(parts):
        if part.results is None:
            continue
        found = {t.trial.number: t for t in part.results.items + part.results.controls}
        shown = [(i, found[t.number]) for i, t in enumerate(trials)
                 if t.number in found and found[t.number].rate is not None]
        if not shown:
            continue
        rates = [t.rate for _, t in shown]
        low = [t.rate - t.ci95[0] for _, t in shown]  # type: ignore[index,operator]
        high = [t.ci95[1] - t.rate for _, t in shown]  # type: ignore[index,operator]
        ax.barh([y[i] + (k - (len(parts) - 1) / 2) * height for i, _ in shown], rates, height,
                xerr=[low, high], color=_GROUP_COLOURS[part.group], ecolor="#222222", capsize=2,
                label=part.group)
    ax.set_yticks(y, [f"#{t.number} {where(t)}: {t.intended}" for t in trials], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("share of the group that chose the intended word")
    ax.legend(fontsize=8, loc="lower right")


def _label(t: TrialResult) -> str:
    where = f" {t.trial.target}" if t.trial.target is not None else \
        f" {t.trial.source.get('profile', '')}"
    return f"#{t.trial.number}{where}: {t.trial.intended}"


def _rate_panel(ax, trials: tuple[TrialResult, ...], title: str, chance: float) -> None:
    shown = [t for t in trials if t.rate is not None]
    y = np.arange(len(shown))
    rates = [t.rate for t in shown]
    low = [t.rate - t.ci95[0] for t in shown]  # type: ignore[index]
    high = [t.ci95[1] - t.rate for t in shown]  # type: ignore[index]
    ax.barh(y, rates, xerr=[low, high], color="#4c72b0", ecolor="#222222", capsize=3)
    ax.axvline(chance, color="#c44e52", linestyle="--", linewidth=1, label=f"chance ({chance:.2f})")
    ax.set_yticks(y, [_label(t) for t in shown], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("share of the panel that chose the intended word")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower right")


def _recognition(figure, results: Results) -> None:
    chance = 1 / len(results.study.choices)
    axes = figure.subplots(1, 2 if results.controls else 1, squeeze=False)[0]
    _rate_panel(axes[0], results.items, "items", chance)
    if results.controls:
        _rate_panel(axes[1], results.controls, "controls (catch trials)", chance)


def _matrix(ax, rows: tuple[str, ...], columns: tuple[str, ...], counts: np.ndarray,
            title: str) -> None:
    totals = counts.sum(axis=1, keepdims=True)
    shares = np.divide(counts, totals, out=np.zeros(counts.shape, float), where=totals > 0)
    ax.imshow(shares, cmap="Blues", vmin=0, vmax=1, aspect="auto")
    for (i, j), n in np.ndenumerate(counts):
        if n:
            ax.text(j, i, str(n), ha="center", va="center", fontsize=7,
                    color="white" if shares[i, j] > 0.6 else "black")
    ax.set_xticks(range(len(columns)), columns, rotation=45, ha="right", fontsize=7)
    ax.set_yticks(range(len(rows)), rows, fontsize=7)
    ax.set_xlabel("chosen")
    ax.set_ylabel("intended")
    ax.set_title(title, fontsize=9)


def _confusion(figure, results: Results) -> None:
    axes = figure.subplots(1, 2 if results.controls else 1, squeeze=False)[0]
    _matrix(axes[0], *results.confusion_items, "items")
    if results.controls:
        _matrix(axes[1], *results.confusion_controls, "controls (catch trials)")


def _agreement(figure, results: Results) -> None:
    left, right = figure.subplots(1, 2)
    shown = [c for c in results.coefficients if c.estimate is not None]
    y = np.arange(len(shown))
    for i, c in zip(y, shown):
        est = c.estimate
        assert est is not None
        left.plot([est.value], [i], "o", color="#4c72b0")
        if est.low is not None and est.high is not None:
            left.plot([est.low, est.high], [i, i], "-", color="#4c72b0")
    left.axvline(0, color="#888888", linewidth=0.8)
    left.set_yticks(y, [c.name.replace("krippendorff_", "").replace("_", " ") for c in shown],
                    fontsize=7)
    left.invert_yaxis()
    left.set_xlim(-1.05, 1.05)
    left.set_title("coefficients", fontsize=9)
    people = [r for r in results.reviewers if r.agreement is not None]
    right.barh(np.arange(len(people)), [r.agreement for r in people], color="#55a868")
    for i, r in enumerate(people):
        right.text(r.agreement, i, f" {r.agreement:.2f}", va="center", fontsize=7)
    right.set_yticks(np.arange(len(people)), [r.name for r in people], fontsize=7)
    right.invert_yaxis()
    right.set_xlim(0, 1)
    right.set_xlabel("share of items: chose what most others chose")
    right.set_title("each reviewer against the rest", fontsize=9)


def _times(figure, results: Results) -> None:
    ax = figure.subplots()
    names = sorted({who for who, *_ in results.times})
    data, labels = [], []
    for name in names:
        for phase in ("blind", "informed"):
            values = [s for who, _, p, s in results.times if who == name and p == phase]
            if values:
                data.append(values)
                labels.append(f"{name}\n{phase}")
    if data:
        ax.boxplot(data)
        ax.set_xticks(range(1, len(labels) + 1), labels, fontsize=7)
    ax.set_ylabel("seconds")
