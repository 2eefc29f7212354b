"""The fit on profiles made in memory (the store's side is tests/review/test_rule_fit.py): a
panel whose fear-sadness faces follow rules of their own is fitted per pair, in either order of
the pair; the written values are rounded and inside each parameter's span."""

from __future__ import annotations

import numpy as np
import pytest

from fapreview.core.fit import LO, HI, DIGITS
from fapreview.core.fit_model import Example, geometry
from fapreview.core.fit_errors import pooled
from fapreview.core.fit_run import fit_all, score
from fapreview.core.generate import Options, Request, generate
from fapreview.core.ruleset import DEFAULT, Params, RuleSet

#: One rule set for every pair, and fear+sadness's own weights and rule 4 factor.
HIDDEN = RuleSet("hidden", Params(activation_shift=5.0, length_factor=0.7, rule4_factor=0.4),
                 pairs={"fear+sadness": {"weight_start": 0.6, "weight_end": 0.9,
                                         "rule4_factor": 0.3}})
FEAR_SADNESS = [(-0.3, -2.5), (-1.0, -2.3), (0.8, -2.4), (-1.6, -2.0), (0.3, -2.6), (-1.9, -2.0)]
OTHERS = [(1.0, -2.6), (2.0, -0.5), (2.5, 1.0), (1.5, 2.5), (-1.0, 2.0)]


def _examples(lexicon, library) -> tuple[list[Example], list[dict]]:
    requests = [Request(None, a, e, pair=("fear", "sadness")) for a, e in FEAR_SADNESS]
    requests[1] = Request(None, -1.0, -2.3, pair=("sadness", "fear"))  # the other way round
    requests += [Request(None, a, e) for a, e in OTHERS]
    examples: list[Example] = []
    bases: list[dict] = []
    for rid, req in enumerate(requests):
        made = generate(req, lexicon, library)
        hidden = generate(Request(req.term, req.activation, req.evaluation, req.pair,
                                  Options(rules=HIDDEN, samples=0)), lexicon, library)
        pair, a_i, anchors, t = geometry(made.context, DEFAULT)
        for c, h in zip(made.candidates, hidden.candidates, strict=True):
            examples.append(Example(f"candidate {len(examples)}", rid, len(examples), pair, a_i,
                                    anchors, t, {f: e.inputs for f, e in c.trace.items()},
                                    dict(h.faps), revision_id=len(examples)))
            bases.append(dict(c.faps))
    return examples, bases


def test_a_pair_of_its_own_is_fitted_on_its_own(lexicon, library):
    examples, bases = _examples(lexicon, library)
    fit = fit_all(examples, bases, "pairs", {"source": "a test"}, per_pair=True, held_out_error=False)
    own = fit.rule_set.pairs["fear+sadness"]
    for name, hidden in HIDDEN.pairs["fear+sadness"].items():
        assert own[name] == pytest.approx(hidden, rel=0.05), name
    for name in ("activation_shift", "length_factor"):
        assert getattr(fit.rule_set.params, name) == pytest.approx(
            getattr(HIDDEN.params, name), rel=0.1), name
    # the pair fitted both ways round: sadness+fear is served mirrored, and comes out right
    assert score(examples, fit.rule_set).overall < 0.1 * score(examples, DEFAULT).overall


def test_fitted_values_are_written_rounded_inside_their_spans(lexicon, library):
    examples, bases = _examples(lexicon, library)
    fit = fit_all(examples[:8], bases[:8], "short", {"source": "a test"}, held_out_error=False)
    values = np.array(fit.rule_set.params.values())
    assert np.all(values >= LO) and np.all(values <= HI)
    assert all(float(f"{v:.{DIGITS}g}") == v for v in values)


@pytest.mark.parametrize("per_pair", [False, True])
def test_the_held_out_step_comes_close_to_refitting(lexicon, library, monkeypatch, per_pair):
    """Beyond EXACT requests each one is left out by one Gauss-Newton step instead of a refit:
    on these eleven requests both ways give about the same error (per request for the global
    fit; pooled per pair, where a pair of two requests keeps one to fit)."""
    from fapreview.core import fit_held_out
    examples, bases = _examples(lexicon, library)
    exact = fit_all(examples, bases, "exact", {"source": "a test"}, per_pair=per_pair)
    monkeypatch.setattr(fit_held_out, "EXACT", 0)
    stepped = fit_all(examples, bases, "stepped", {"source": "a test"}, per_pair=per_pair)
    assert (exact.held_out_by, stepped.held_out_by) == (fit_held_out.REFITTED,
                                                         fit_held_out.STEPPED)
    assert len(exact.held_out) == len(stepped.held_out) == 11
    for a, b in zip(exact.held_out, stepped.held_out, strict=True):
        assert a.label == b.label and a.default == b.default
        if not per_pair:
            assert b.fitted == pytest.approx(a.fitted, rel=0.25, abs=1.0), a.label
    ours, theirs = pooled(stepped.held_out), pooled(exact.held_out)
    assert ours is not None and theirs is not None
    assert ours.fitted == pytest.approx(theirs.fitted, rel=0.25)
    assert ours.fitted < ours.default
