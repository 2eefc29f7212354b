"""``rules fit`` on real reviews, on both engines: a simulated panel whose corrections come from a
hidden rule set (plus noise) is recovered, and a word it left out is predicted; Table 2's
depressed as one corrected profile; and the fits that cannot say much (nothing approved, one
profile, contradictory corrections) say which parameters they cannot estimate."""

from __future__ import annotations

from pathlib import Path

import pytest

from rules_helpers import HIDDEN, WORDS, bound_difference, request, simulate_panel
from fapreview.core.correction import Correction
from fapreview.core.fit import FitError
from fapreview.core.fit_errors import pooled
from fapreview.core.fit_run import fit_all
from fapreview.core.generate import Options, Request, generate
from fapreview.core.reproduce import DEPRESSED, compare_table2, fixed_readings
from fapreview.core.ruleset import DEFAULT, NAMES
from fapreview.review.rule_fit import collect, fit_store, weight
from fapreview.review.store import Store
from fapreview.review.study.records import Figures


@pytest.fixture(scope="module", params=["sqlite", "postgresql"])
def panel(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory,
          lexicon, library) -> tuple[str | Path, dict[int, dict[int, tuple[int, int]]]]:
    """A review whose panel corrected every candidate of a dozen words to the hidden rules'."""
    if request.param == "sqlite":
        target: str | Path = tmp_path_factory.mktemp("panel") / "panel.sqlite3"
    else:
        pg = request.getfixturevalue("pg")
        target = pg.url(pg.new_database())
    return target, simulate_panel(target, lexicon, library)


def test_the_fit_recovers_the_hidden_rules(panel) -> None:
    target, approved = panel
    with Store.open(target, readonly=True) as store:
        fit, found = fit_store(store, "recovered")
    assert len(found.examples) == len(approved) and not found.skipped
    for estimate in fit.estimates:
        hidden = getattr(HIDDEN.params, estimate.name)
        assert estimate.constrained, estimate
        assert abs(estimate.value - hidden) <= 0.1 * abs(hidden), estimate
    # what it used, by id: every revision and both approving verdicts of each
    used = fit.rule_set.provenance["fit"]
    assert used["candidates"] == sorted(approved) and len(used["revisions"]) == len(approved)
    assert len(used["verdicts"]) == 2 * len(approved)
    # its own leave-one-request-out error: far nearer than the default rules'
    held_out = pooled(fit.held_out)
    assert held_out is not None and held_out.fitted <= 0.5 * held_out.default


def test_a_word_left_out_is_generated_nearer_the_panel(panel, lexicon, library) -> None:
    """Each word in turn: the rules fitted to the other eleven generate it, and its candidates
    are compared with the panel's approved profiles, bound by bound, as the default rules' are."""
    target, approved = panel
    with Store.open(target, readonly=True) as store:
        found = collect(store)
        rows = {r.id: r for r in store.candidates()}
    fitted_total = default_total = 0.0
    for i, word in enumerate(WORDS):
        request_id = i + 1
        keep = [k for k, ex in enumerate(found.examples) if ex.request_id != request_id]
        fit = fit_all([found.examples[k] for k in keep], [found.bases[k] for k in keep],
                      "eleven", {"source": "a test"}, held_out_error=False)
        ours = generate(request(word, fit.rule_set), lexicon, library).candidates
        base = generate(request(word), lexicon, library).candidates
        theirs = {rows[cid].key.split(".")[0]: faps for cid, faps in approved.items()
                  if rows[cid].request_id == request_id}
        for mine, default in zip(ours, base, strict=True):
            fitted_total += bound_difference(mine.faps, theirs[mine.id])[0]
            default_total += bound_difference(default.faps, theirs[default.id])[0]
    assert fitted_total <= 0.5 * default_total, (fitted_total, default_total)


def _table2_review(store: Store, lexicon, library) -> None:
    """Depressed under the default rules, its fear P(0) + sadness P(0) candidate corrected to
    Table 2's published depressed, approved by two reviewers."""
    store.add_result(generate(Request("depressed", options=Options(samples=1)), lexicon,
                              library), "anna")
    first = next(r for r in store.candidates() if r.key == "fear0+sadness0")
    revised = store.add_revision("anna", first.id, Correction("the paper's Table 2",
                                                              ranges=DEPRESSED), samples=1)
    for who in ("anna", "bob"):
        store.record_verdict(who, revised.id, "approve")


def test_table2_as_one_corrected_profile(store: Store, lexicon, library) -> None:
    _table2_review(store, lexicon, library)
    fit, _ = fit_store(store, "table2")
    ours = compare_table2(lexicon, library, Options(rules=fit.rule_set, samples=0), "fitted")
    best = min(fixed_readings(lexicon, library), key=lambda c: c.mean_abs_diff)
    assert best.mean_abs_diff == pytest.approx(74.58, abs=0.01)  # as-printed, shifted
    assert ours.mean_abs_diff < best.mean_abs_diff and ours.mean_abs_diff < 5.0
    # one profile at one point of one arc cannot fix every parameter: it says which
    loose = {e.name: e for e in fit.estimates if not e.constrained}
    assert loose["category_power"].status == "unconstrained"  # no word of a category
    assert {"weight_start", "weight_end"} <= set(loose)  # one t: only their blend at it
    assert set(fit.rule_set.provenance["fit"]["unconstrained"]) == set(loose)
    assert fit.held_out == ()  # one request: nothing to leave out


def test_nothing_approved_is_not_fitted(store: Store, lexicon, library) -> None:
    store.add_result(generate(Request("depressed", options=Options(samples=0)), lexicon,
                              library), "anna")
    with pytest.raises(FitError) as err:
        fit_store(store, "none")
    said = str(err.value)
    assert "nothing is approved" in said and "\n" not in said
    assert all(name in said for name in NAMES) and "unconstrained" in said


def test_contradictory_corrections_leave_their_parameters_unconstrained(store: Store, lexicon,
                                                                        library) -> None:
    """Two corrections of each of terrified's candidates, one stronger and one weaker than the
    rules, all approved, beside depressed approved as the rules made it: category_power, which
    only terrified informs, cannot be estimated, and the report says why; depressed's rule 2 and
    rule 4 FAPs still fix the length factor and rule 4's."""
    for term in ("terrified", "depressed"):
        store.add_result(generate(Request(term, options=Options(samples=0)), lexicon, library),
                         "anna")
    rows = store.candidates()
    for row in rows:
        if row.label == "depressed":
            store.record_verdict("anna", row.id, "approve")
            continue
        faps = store.candidate(row.id).candidate.faps
        for factor, why in ((1.4, "stronger"), (0.6, "weaker")):
            ranges = {f: (round(lo * factor), round(hi * factor)) for f, (lo, hi) in faps.items()}
            revised = store.add_revision("anna", row.id, Correction(why, ranges=ranges), samples=0)
            store.record_verdict("anna", revised.id, "approve")
    fit, found = fit_store(store, "contrary")
    estimates = {e.name: e for e in fit.estimates}
    assert estimates["category_power"].status == "unconstrained"
    assert "contradict" in estimates["category_power"].why
    assert estimates["length_factor"].constrained and estimates["rule4_factor"].constrained
    assert fit.rule_set.params.category_power == DEFAULT.params.category_power
    assert fit.contradictory and all("raise it" in why and "lower it" in why
                                     for why in fit.contradictory)


def test_a_profile_weighs_as_the_panel_approved_it(store: Store, lexicon, library) -> None:
    store.add_result(generate(Request("depressed", options=Options(samples=2)), lexicon,
                              library), "anna")
    for who in ("anna", "bob", "carl"):
        store.record_verdict(who, 1, "approve")
    store.record_verdict("dora", 1, "reject")
    store.record_verdict("anna", "1/1", "approve")
    # (3 - 1) on the candidate, (1 - 0) on its first sample; no study tested it
    examples = collect(store).examples
    assert [e.weight for e in examples] == [3.0] and examples[0].revision_id is None
    assert examples[0].verdict_ids == (1, 2, 3, 5)  # the approving ones
    # a study that recognised it 6 times in 8: 3 * 2 * (6 + 1) / (8 + 2) = 4.2
    tested = Figures(1, "s", 1, "depressed", 0.75, 8, None, 0)
    assert weight(3, [tested]) == pytest.approx(4.2)
    assert weight(0, []) == 1.0  # approved by a policy that counts no net vote: one
