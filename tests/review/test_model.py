"""Random sequences of verdicts and undos against a plain model: each reviewer's current verdict
follows an undo stack, the tallies kept by the trigger always equal a recount of the log, and the
log only grows."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from review_helpers import make_result
from fapreview.core.review_terms import Target
from fapreview.review.policy import Tally
from fapreview.review.store import Store

REVIEWERS = ("anna", "bob", "carl")
TARGETS = ("1", "2", "1/1", "1/2", "2/1")
ops = st.lists(
    st.one_of(
        st.tuples(st.just("verdict"), st.sampled_from(REVIEWERS), st.sampled_from(TARGETS),
                  st.sampled_from(("approve", "reject", "skip"))),
        st.tuples(st.just("undo"), st.sampled_from(REVIEWERS)),
    ),
    max_size=40,
)


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(sequence=ops)
def test_store_matches_an_undo_stack_model(new_target, sequence: list[tuple[str, ...]]) -> None:
    with Store.open(new_target()) as store:  # a fresh database per example, on either engine
        store.add_result(make_result(candidates=2, samples=2), "anna")
        current: dict[tuple[str, Target], str | None] = {}
        stacks: dict[str, list[tuple[Target, str | None]]] = {r: [] for r in REVIEWERS}
        rows = 0
        for op in sequence:
            if op[0] == "verdict":
                _, who, text, verdict = op
                target = Target.parse(text)
                stacks[who].append((target, current.get((who, target))))
                current[(who, target)] = verdict
                store.record_verdict(who, text, verdict)  # type: ignore[arg-type]
                rows += 1
            else:
                who = op[1]
                undone = store.undo(who)
                if not stacks[who]:
                    assert undone is None
                    continue
                target, previous = stacks[who].pop()
                current[(who, target)] = previous
                assert undone is not None and undone.target == target and undone.verdict == previous
                rows += 1
        assert len(store.history()) == rows
        assert store.check().problems == ()
        for detail in store.candidate_details():
            tallies = {detail.row.target: detail.row.tally} | {s.target: s.tally for s in detail.samples}
            for target, tally in tallies.items():
                votes = [v for (who, t), v in current.items() if t == target]
                assert tally == Tally(votes.count("approve"), votes.count("reject"), votes.count("skip"))
