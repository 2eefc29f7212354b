"""The no-peeking rule, by hand and as properties."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from fapreview.core.blinding import revealed


def test_the_rule_by_hand() -> None:
    mine = {(1, None): None, (1, 0): "approve", (1, 1): None,     # one sample of two judged
            (2, None): "reject", (2, 0): None,                     # the whole candidate judged
            (3, None): None, (3, 0): "skip", (3, 1): "approve",    # every sample judged
            (4, None): None}                                       # a candidate without samples
    assert revealed(mine) == {(1, 0), (2, None), (2, 0), (3, None), (3, 0), (3, 1)}
    assert revealed({(5, 0): "approve"}) == {(5, None), (5, 0)}  # samples alone name their candidate


verdicts = st.sampled_from([None, "approve", "reject", "skip"])


@given(st.dictionaries(st.tuples(st.integers(0, 4), st.one_of(st.none(), st.integers(0, 3))),
                       verdicts, max_size=20))
def test_nothing_unjudged_is_revealed_and_everything_judged_is(mine: dict) -> None:
    shown = revealed(mine)
    for (c, s), v in mine.items():
        whole = mine.get((c, None)) is not None
        if s is not None:
            assert ((c, s) in shown) == (v is not None or whole)
        elif (c, None) in shown:
            assert whole or all(w is not None for (c2, s2), w in mine.items() if c2 == c and s2 is not None)
