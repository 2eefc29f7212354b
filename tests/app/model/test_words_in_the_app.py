"""Issue #21 (2) and #20's name rule in the app: the word field's request and the reviewer
dialog's name go through the core's normaliser, so that a word typed with other spaces, letter
case or Unicode form is the request stored, and "José" typed decomposed is the reviewer typed
composed. The controller over a real store (a temporary SQLite file); Qt is absent."""

from __future__ import annotations

import unicodedata

import pytest

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.controller import ReviewController
from fapreview.app.model.ports import AlreadyStoredError
from fapreview.core.errors import FapreviewError
from fapreview.core.generate import Options, Request

JOSE_NFC = unicodedata.normalize("NFC", "José")
JOSE_NFD = unicodedata.normalize("NFD", "José")


@pytest.mark.parametrize("typed", [" SUSPICIOUS ", "Suspicious", "suspicious\u00a0"])
def test_a_word_typed_another_way_is_the_request_stored(controller, typed):
    n = len(controller.items)
    with pytest.raises(AlreadyStoredError):
        controller.generate(Request(typed, options=Options(samples=3)))
    assert len(controller.items) == n  # main: four more candidates, the same seeds


def test_a_reviewer_typed_decomposed_is_the_one_typed_composed(db_path, lexicon, library):
    store = StoreAdapter.open(db_path)
    c = ReviewController(lexicon, library, store, JOSE_NFC)
    c.generate(Request("suspicious", options=Options(samples=1)))
    c.set_reviewer(JOSE_NFD)
    assert c.reviewer == JOSE_NFC
    c.set_reviewer(" josé ")
    assert c.reviewer == JOSE_NFC
    assert store.reviewers() == [JOSE_NFC]
    c.close()


def test_a_reviewer_name_that_cannot_be_seen_is_refused(controller):
    with pytest.raises(FapreviewError, match="U\\+200B ZERO WIDTH SPACE"):
        controller.set_reviewer("re\u200bv")
    assert controller.reviewer == "rev"
