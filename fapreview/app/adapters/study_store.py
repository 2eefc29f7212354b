"""The study port over the store's recognition studies (:attr:`Store.studies`): converts the
store's records into the app's plain types; no SQL, no Qt. The Results tab's statistics and
figures are the report's own (:mod:`fapreview.review.study.results` and ``plots``), so the app
shows what ``fapreview study report`` writes."""

from __future__ import annotations

from ...review import Store
from ...review.study.plots import FIGURES, render_all
from ...review.study.protocol import StudyError
from ...review.study.records import Progress, Study
from ...review.study.results import compute
from ..model.study_ports import (Coefficient, ItemRate, StudyInfo, StudyListItem, StudyResults,
                                 StudyState, TrialView)


def _info(s: Study) -> StudyInfo:
    return StudyInfo(s.id, s.name, s.choices, s.settings.mode, s.settings.timing, len(s.trials),
                     len(s.items))


def _state(p: Progress) -> StudyState:
    nxt = None
    if p.next is not None:
        phase, trial = p.next
        nxt = TrialView(trial.number, phase, trial.values,
                        trial.intended if phase == "informed" else None)
    blind = [a for (_, phase), a in p.current.items() if phase == "blind"]
    last = None
    if blind and p.done("blind") < p.total("blind"):  # corrected until the words may show
        answer = max(blind, key=lambda a: a.id)
        last = TrialView(answer.number, "blind", p.study.trial(answer.number).values)
    return StudyState(_info(p.study), nxt, p.done("blind"), p.total("blind"), p.done("informed"),
                      p.total("informed"), last)


class StudyAdapter:
    """:class:`~fapreview.app.model.study_ports.StudyPort` over one open store, as its reader may
    see it (the window's reviewer's sight, or the lead view): an open study's results are
    interim and the lead's only."""

    def __init__(self, store: Store) -> None:
        self.store = store

    def studies(self) -> list[StudyListItem]:
        return [StudyListItem(r.id, r.name, r.mode, r.items, r.controls, r.answers)
                for r in self.store.studies.list()]

    def start(self, study_id: int, reviewer: str) -> StudyState:
        return _state(self.store.studies.start(study_id, reviewer))

    def answer(self, study_id: int, number: int, reviewer: str, *, label: str | None = None,
               intensity: int | None = None, confidence: int | None = None,
               similarity: int | None = None, seconds: float | None = None,
               correct: bool = False, uuid: str | None = None) -> StudyState:
        self.store.studies.answer(study_id, number, reviewer, label=label, intensity=intensity,
                                  confidence=confidence, similarity=similarity, seconds=seconds,
                                  correct=correct, uuid=uuid)
        return _state(self.store.studies.progress(study_id, reviewer))

    def results(self, study_id: int) -> StudyResults:
        data = self.store.studies.report_data(study_id)
        study, log = data.study, data.log
        if not log:
            raise StudyError(f"study {study_id} has no answers of the lab panel yet"
                             + (" (its online raters' are in `fapreview study report`)"
                                if data.runs else "; there is nothing to report"))
        r = compute(study, log, dict(data.sessions))
        coefficients = tuple(
            Coefficient(c.name, c.estimate.value, c.estimate.low, c.estimate.high, c.why_not)
            if c.estimate else Coefficient(c.name, None, None, None, c.why_not)
            for c in r.coefficients)
        rates = tuple(ItemRate(t.trial.number, t.trial.kind,
                               str(t.trial.target or t.trial.source.get("profile", "")),
                               t.trial.word, t.answers, t.rate,
                               *(t.ci95 if t.ci95 else (None, None)))
                      for t in sorted(r.items + r.controls, key=lambda t: t.trial.number))
        interim = study.closed is None
        pngs = render_all(r, " (INTERIM)" if interim else "")
        return StudyResults(_info(study), len(log), coefficients, rates,
                            tuple((title, pngs[name]) for name, title in FIGURES), interim)
