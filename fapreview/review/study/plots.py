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
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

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


def render_all(results: Results) -> dict[str, bytes]:
    """File name -> PNG bytes of every figure."""
    makers: dict[str, Callable[[Figure, Results], None]] = {
        "recognition.png": _recognition, "confusion.png": _confusion,
        "agreement.png": _agreement, "times.png": _times}
    return {name: _png(makers[name], results, title) for name, title in FIGURES}


def _png(draw: Callable[[Figure, Results], None], results: Results, title: str) -> bytes:
    import matplotlib.style
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    with matplotlib.style.context("default"):
        figure = Figure(figsize=(10, 5.5), dpi=DPI, layout="constrained")
        FigureCanvasAgg(figure)
        draw(figure, results)
        figure.suptitle(f"{results.study.name} (study {results.study.id}): {title}", fontsize=11)
        buf = io.BytesIO()
        figure.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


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
