"""The request form's rule sets, in a real window over a real review: the default and literal
rules and every set the review keeps are offered; a fitted set generates candidates that record
it (a request of its own), with the rule options' own controls off; and the panel's approved
correction of the word comes back as a remembered candidate."""

from __future__ import annotations

from PySide6.QtCore import Qt

from fapreview.core.correction import Correction
from fapreview.core.generate import Options, Request, generate
from fapreview.core.ruleset import Params, RuleSet

FITTED = RuleSet("panel", Params(weight_start=0.3, rule4_factor=0.4),
                 provenance={"source": "a fit of the panel's corrections"})


def _choose(qtbot, window, word: str) -> None:
    window.form.search.setFocus()
    qtbot.keyClicks(window.form.search, word)
    qtbot.keyClick(window.form.search, Qt.Key.Key_Return)
    window.form.samples.setValue(1)


def test_the_form_generates_with_a_kept_set(qtbot, make_window, store, render, lexicon,
                                            library):
    store.store.add_rule_set(FITTED, "lena")
    window = make_window(store, render, reviewer="ada")
    form = window.form
    offered = [form.rules.itemText(i) for i in range(form.rules.count())]
    assert offered == ["default", "literal", "panel"]
    assert "a fit of the panel's corrections" in form.rules.itemData(2, Qt.ItemDataRole.ToolTipRole)
    assert form.weights.isEnabled()
    form.rules.setCurrentIndex(2)
    assert not form.weights.isEnabled() and not form.length_factor.isEnabled()
    _choose(qtbot, window, "depressed")
    assert form.options().rule_set == FITTED
    qtbot.mouseClick(form.generate_button, Qt.MouseButton.LeftButton)
    result = store.store.result(1)
    assert result.request.options.rule_set == FITTED
    assert result.candidates[0].profile.provenance["rules"]["name"] == "panel"
    assert result.candidates[0].trace[3].params["rule4_factor"] == 0.4
    # the same word with the default rules is another request, not "already stored"
    form.rules.setCurrentIndex(0)
    assert form.weights.isEnabled()
    qtbot.mouseClick(form.generate_button, Qt.MouseButton.LeftButton)
    assert len({c.request_id for c in store.store.candidates()}) == 2


def test_the_form_offers_the_panel_s_last_correction(qtbot, make_window, store, render, lexicon,
                                                     library):
    review = store.store
    review.add_result(generate(Request("depressed", options=Options(samples=1)), lexicon,
                               library), "ada")
    revised = review.add_revision("ada", 1, Correction("jaw too open", ranges={3: (100, 150)}),
                                  samples=1)
    for who in ("ada", "bo"):
        review.record_verdict(who, revised.id, "approve")
    window = make_window(store, render, reviewer="ada")
    _choose(qtbot, window, "depressed")
    window.form.seed.setValue(9)
    qtbot.mouseClick(window.form.generate_button, Qt.MouseButton.LeftButton)
    stored = [row.id for row in review.candidates(request_id=2)]
    keys = [item.key for item in window.controller.items if item.id in stored]
    assert keys[-1] == f"fear0+sadness0.r1.mem{revised.id}" and len(keys) == 5
    assert window.controller.current_candidate.id == stored[0]  # the rules' own come first
    assert dict(review.result(2).candidates[-1].faps)[3] == (100, 150)
