"""Who may have the lead view (every verdict, status and answer, also of what one has not judged):
on a server a role in fapreview_lead, which the server's membership decides; on a file, which has
no roles, the reviewer who stored the review's first request. Anyone else is refused, before
anything is recorded, by the store (so by the app and by ``--all`` alike)."""

from __future__ import annotations

from pathlib import Path

import pytest

from owned_panel import Urls
from review_helpers import make_result
from fapreview.review.errors import StoreRightsError
from fapreview.review.store import Store


def test_on_a_file_the_lead_is_who_stored_the_first_request(tmp_path: Path) -> None:
    with Store.open(tmp_path / "r.sqlite3") as store:
        assert "holds no request yet, so it has no lead" in str(store.lead_refusal("lena"))
        store.add_result(make_result("depressed", candidates=1, samples=2), "Lena")
        store.add_result(make_result("suspicious", candidates=1, samples=2,
                                     pair=("anger", "disgust")), "anna")
        store.record_verdict("anna", "1/1", "approve")
        assert store.lead_refusal("lena") is None  # names are compared without case
        refused = store.lead_refusal("anna")
        assert refused == ("only the lead of this review reads everything: on a file the lead is "
                           "the reviewer who stored its first request (Lena), and anna is not")
        for attempt in (lambda: store.as_lead("anna"),
                        lambda: store.record_lead_view("anna", True)):
            with pytest.raises(StoreRightsError, match="and anna is not"):
                attempt()
        assert store.lead_views() == []
        lead = store.as_lead("LENA")
        assert lead.viewer is None and len(lead.history()) == 1
        assert [(v.reviewer, v.shown) for v in store.lead_views()] == [("Lena", True)]


def test_on_a_server_the_roles_membership_decides(owned: Urls) -> None:
    with Store.open(owned.alice) as alice:
        assert "only a lead of the panel reads everything; the role alice is not one" in str(
            alice.lead_refusal("alice"))
        with pytest.raises(StoreRightsError):
            alice.as_lead("alice")
    with Store.open(owned.keeper) as keeper:  # the owner reads everything, and is no lead
        assert "it owns the review" in str(keeper.lead_refusal("keeper"))
    with Store.open(owned.lena) as lena:  # a role in fapreview_lead: the membership decides
        assert lena.lead_refusal("lena") is None
        lena.as_lead("lena")
    with Store.open(owned.admin) as admin:
        assert [(v.reviewer, v.shown) for v in admin.lead_views()] == [("lena", True)]
