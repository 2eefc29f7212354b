"""``rules compare``'s figure as PNG bytes: the mean absolute difference per FAP between each of
two rule sets' candidates and what the panel approved (matplotlib's Agg canvas, no pyplot, its
own defaults and no metadata that changes between runs, as the study report's figures)."""

from __future__ import annotations

import io

import numpy as np

from ..core.faps import FAPS
from ..core.fit_run import Scored

DPI = 100


def residuals_png(a: Scored, b: Scored, where: str) -> bytes:
    """Bars per FAP for set ``a`` and set ``b``, side by side (``where``: the review, for the
    title)."""
    import matplotlib.style
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    faps = sorted(set(a.per_fap) | set(b.per_fap))
    x = np.arange(len(faps))
    with matplotlib.style.context("default"):
        figure = Figure(figsize=(max(6.0, 0.35 * len(faps) + 2.0), 4.5), dpi=DPI,
                        layout="constrained")
        FigureCanvasAgg(figure)
        ax = figure.add_subplot()
        for offset, scored in ((-0.2, a), (0.2, b)):
            ax.bar(x + offset, [scored.per_fap.get(f, 0.0) for f in faps], width=0.4,
                   label=f"{scored.rule_set.label}: {scored.overall:.1f} overall")
        ax.set_xticks(x, [f"{f} {FAPS[f].name}" for f in faps], rotation=90, fontsize=7)
        ax.set_ylabel("mean |bound - approved bound| (FAP units)")
        ax.legend(fontsize=8)
        figure.suptitle(f"Residuals per FAP against the approved profiles of {where}",
                        fontsize=10)
        buf = io.BytesIO()
        figure.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()
