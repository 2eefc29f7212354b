"""The JSON reader's nesting limit, found by a walk over the containers alone where the text has
many brackets (the store reads thousands of columns): the same answer as the full walk, for any
value, brackets inside strings included."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fapreview.core.datafile import MAX_DEPTH, _deeper_than, loads
from fapreview.core.errors import FapreviewError


def depth(value: object) -> int:
    if isinstance(value, dict):
        return 1 + max((depth(v) for v in value.values()), default=0)
    if isinstance(value, list):
        return 1 + max((depth(v) for v in value), default=0)
    return 0


texts = st.text(alphabet='[]{}"\\ab', max_size=8)
values = st.recursive(st.integers() | texts, lambda inner: st.lists(inner, max_size=3)
                      | st.dictionaries(texts, inner, max_size=2), max_leaves=30)


@settings(max_examples=300)
@given(values, st.integers(0, MAX_DEPTH + 5))
def test_the_depth_is_that_of_the_value(value, wrap):
    nested = value
    for _ in range(wrap):
        nested = [nested, "]]]}}", {"[": "{"}]
    text = json.dumps(nested)
    if depth(nested):  # a container (the reader walks no scalar)
        assert _deeper_than(nested, depth(nested) - 1)
        assert not _deeper_than(nested, depth(nested))
    if depth(nested) > MAX_DEPTH:
        with pytest.raises(FapreviewError, match=f"nested more than {MAX_DEPTH} deep"):
            loads(text, "x", FapreviewError)
    else:
        assert loads(text, "x", FapreviewError) == nested


def test_many_brackets_shallow_are_read():
    shallow = [[1, "]" * 300, {"a": [2]}]] * 300  # 900 brackets, 4 deep
    assert loads(json.dumps(shallow), "x", FapreviewError) == shallow
