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
from typing import TYPE_CHECKING

import numpy as np

from .records import Study
from .report_parts import Part, where
from .results import Results, TrialResult

if TYPE_CHECKING:  # matplotlib is imported when a report is drawn, not with the store
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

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
    makers: dict[str, Callable[[Figure, Results], None]] = {
        "recognition.png": _recognition, "confusion.png": _confusion,
        "agreement.png": _agreement, "times.png": _times}
    return {name: _png(_drawing(makers[name], results), results.study, title + note)
            for name, title in FIGURES}


def _drawing(draw: Callable[[Figure, Results], None], results: Results) -> Callable[[Figure], None]:
    return lambda figure: draw(figure, results)


def render_groups(study: Study, parts: Sequence[Part], note: str = "") -> dict[str, bytes]:
    """``groups.png``: every face's recognition rate in each group, with its Wilson interval."""
    return {GROUP_FIGURE[0]: _png(lambda f: _groups(f, study, parts), study, GROUP_FIGURE[1] + note)}


def _png(draw: Callable[[Figure], None], study: Study, title: str) -> bytes:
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


def _groups(figure: Figure, study: Study, parts: Sequence[Part]) -> None:
    ax = figure.subplots()
    trials = sorted(study.trials, key=lambda t: (t.kind != "item", t.number))
    y = np.arange(len(trials))
    height = 0.8 / max(1, len(parts))
    for k, part in enumerate(parts):
        if part.results is None:
            continue
        found = {t.trial.number: t for t in part.results.items + part.results.controls}
        shown = [(i, r.rate, r.ci95) for i, t in enumerate(trials) if (r := found.get(t.number))
                 and r.rate is not None and r.ci95 is not None]
        if not shown:
            continue
        ax.barh([float(y[i]) + (k - (len(parts) - 1) / 2) * height for i, _, _ in shown],
                [rate for _, rate, _ in shown], height,
                xerr=[[rate - ci[0] for _, rate, ci in shown], [ci[1] - rate for _, rate, ci in shown]],
                color=_GROUP_COLOURS[part.group], ecolor="#222222", capsize=2, label=part.group)
    ax.set_yticks(y, [f"#{t.number} {where(t)}: {t.intended}" for t in trials], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("share of the group that chose the intended word")
    ax.legend(fontsize=8, loc="lower right")


def _label(t: TrialResult) -> str:
    where = f" {t.trial.target}" if t.trial.target is not None else \
        f" {t.trial.source.get('profile', '')}"
    return f"#{t.trial.number}{where}: {t.trial.intended}"


def _rate_panel(ax: Axes, trials: tuple[TrialResult, ...], title: str, chance: float) -> None:
    shown = [(t, t.rate, t.ci95) for t in trials if t.rate is not None and t.ci95 is not None]
    y = np.arange(len(shown))
    rates = [rate for _, rate, _ in shown]
    low = [rate - ci[0] for _, rate, ci in shown]
    high = [ci[1] - rate for _, rate, ci in shown]
    ax.barh(y, rates, xerr=[low, high], color="#4c72b0", ecolor="#222222", capsize=3)
    ax.axvline(chance, color="#c44e52", linestyle="--", linewidth=1, label=f"chance ({chance:.2f})")
    ax.set_yticks(y, [_label(t) for t, _, _ in shown], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("share of the panel that chose the intended word")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower right")


def _recognition(figure: Figure, results: Results) -> None:
    chance = 1 / len(results.study.choices)
    axes = figure.subplots(1, 2 if results.controls else 1, squeeze=False)[0]
    _rate_panel(axes[0], results.items, "items", chance)
    if results.controls:
        _rate_panel(axes[1], results.controls, "controls (catch trials)", chance)


def _matrix(ax: Axes, rows: tuple[str, ...], columns: tuple[str, ...], counts: np.ndarray,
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


def _confusion(figure: Figure, results: Results) -> None:
    axes = figure.subplots(1, 2 if results.controls else 1, squeeze=False)[0]
    _matrix(axes[0], *results.confusion_items, "items")
    if results.controls:
        _matrix(axes[1], *results.confusion_controls, "controls (catch trials)")


def _agreement(figure: Figure, results: Results) -> None:
    left, right = figure.subplots(1, 2)
    shown = [c for c in results.coefficients if c.estimate is not None]
    y = np.arange(len(shown))
    for i, c in zip(y, shown, strict=True):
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
    for row, r in enumerate(people):
        right.text(r.agreement, row, f" {r.agreement:.2f}", va="center", fontsize=7)
    right.set_yticks(np.arange(len(people)), [r.name for r in people], fontsize=7)
    right.invert_yaxis()
    right.set_xlim(0, 1)
    right.set_xlabel("share of items: chose what most others chose")
    right.set_title("each reviewer against the rest", fontsize=9)


def _times(figure: Figure, results: Results) -> None:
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
