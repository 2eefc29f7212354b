"""Rule sets kept in a review (both engines): by name and digest, never changed, stored by the lead
on a server; a request made with one records it, is a request of its own, and the export says
which set made each approved profile."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pg_server import Panel
from review_helpers import raw_connection, raw_errors
from fapreview.cli.main import main
from fapreview.core.generate import Options, Request, generate
from fapreview.core.ruleset import DEFAULT, Params, RuleSet
from fapreview.core.errors import UnknownTargetError
from fapreview.review.errors import DuplicateRequestError, StoreError, StoreRightsError
from fapreview.review.rights import grant
from fapreview.review.store import Store

FITTED = RuleSet("panel", Params(weight_start=0.3, rule4_factor=0.4),
                 provenance={"source": "a test's fit"})


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_a_set_is_kept_once_by_name_and_digest(store: Store) -> None:
    first = store.add_rule_set(FITTED, "anna")
    assert store.add_rule_set(FITTED, "bob").id == first.id  # the same set: the same row
    newer = RuleSet("panel", Params(rule4_factor=0.45), provenance={"source": "a refit"})
    second = store.add_rule_set(newer, "anna")
    assert [r.id for r in store.rule_sets()] == [first.id, second.id]
    assert store.rule_set("panel").rule_set == newer  # a name means its latest set
    assert store.rule_set(FITTED.digest[:10]).rule_set == FITTED  # a digest's start, the one
    assert store.rule_set("panel").rule_set.provenance["source"] == "a refit"
    with pytest.raises(UnknownTargetError, match="holds no rule set called 'other'.*panel"):
        store.rule_set("other")
    with pytest.raises(StoreError, match="built-in"):
        store.add_rule_set(RuleSet("default", Params(rule4_factor=0.3)), "anna")


def test_a_kept_set_is_never_changed(store: Store) -> None:
    store.add_rule_set(FITTED, "anna")
    conn = raw_connection(store)
    try:
        for sql in ("UPDATE rule_sets SET body = '{}'", "DELETE FROM rule_sets"):
            with pytest.raises(raw_errors(), match="never changed"):
                conn.execute(sql)
    finally:
        conn.close()
    assert store.rule_set("panel").rule_set == FITTED


def test_a_request_made_with_a_set_is_a_request_of_its_own(store: Store, lexicon, library) -> None:
    plain = generate(Request("depressed", options=Options(samples=1)), lexicon, library)
    fitted = generate(Request("depressed", options=Options(samples=1, rules=FITTED)), lexicon,
                      library)
    store.add_result_once(plain, "anna")
    request_id = store.add_result_once(fitted, "anna")  # not the same request: stored
    assert [r.name for r in store.rule_sets()] == ["panel"]  # kept with the request
    with pytest.raises(DuplicateRequestError):
        store.add_result_once(fitted, "anna")
    stored = store.result(request_id)
    assert stored.request.options.rule_set == FITTED
    assert stored.candidates[0].profile.provenance["rules"] == {"name": "panel",
                                                                "digest": FITTED.digest}
    assert stored.candidates[0].faps == fitted.candidates[0].faps


def test_the_export_says_which_set_made_each_profile(store: Store, lexicon, library,
                                                     tmp_path: Path) -> None:
    from fapreview.review.export import export
    store.add_result(generate(Request("depressed", options=Options(samples=1)), lexicon, library),
                     "anna")
    store.add_result(generate(Request("guilty", options=Options(samples=1, rules=FITTED)),
                              lexicon, library), "anna")
    for cid in (1, 5):
        store.record_verdict("anna", cid, "approve")
    export(store, tmp_path / "out")
    profiles = json.loads((tmp_path / "out" / "profiles.json").read_text("utf-8"))["profiles"]
    made = {p["archetype"]: p["provenance"]["rules"] for p in profiles}
    assert made == {"depressed": {"name": "default", "digest": DEFAULT.digest},
                    "guilty": {"name": "panel", "digest": FITTED.digest}}


def test_review_add_uses_a_set_kept_in_the_review(target: str | Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "panel.json"
    path.write_text(FITTED.text(), "utf-8")
    db = ["--db", str(target), "--reviewer", "anna"]
    code, out, _ = run(capsys, "rules", "add", str(path), *db)
    assert code == 0 and "panel (sha256" in out
    code, out, _ = run(capsys, "review", "add", "depressed", "--rules", "panel", *db)
    assert code == 0 and f"rule set panel (sha256 {FITTED.digest[:12]})" in out
    code, out, _ = run(capsys, "review", "show", "1", *db)
    assert f"rule set panel (sha256 {FITTED.digest[:12]})" in out and "weights=" not in out
    code, _, err = run(capsys, "review", "add", "depressed", "--rules", "nosuch", *db)
    assert code == 2 and "holds no rule set called 'nosuch'" in err and len(err.splitlines()) == 1
    code, out, _ = run(capsys, "rules", "list", *db)
    assert code == 0 and out.startswith("#1") and "a test's fit" in out


def test_on_a_server_the_lead_keeps_rule_sets(pg: Panel) -> None:
    name = pg.new_database()
    url = pg.url(name)
    with Store.open(url) as owner:
        owner.ensure_reviewer("lena")
    grant(url, "anna")
    grant(url, "lena", lead=True)
    with Store.open(pg.url(name, "anna")) as anna:
        with pytest.raises(StoreRightsError):
            anna.add_rule_set(FITTED, "anna")
    with Store.open(pg.url(name, "lena")) as lena:
        lena.add_rule_set(FITTED, "lena")
    with Store.open(pg.url(name, "anna")) as anna:  # every reviewer's form offers it
        assert [r.rule_set for r in anna.rule_sets()] == [FITTED]


def test_a_request_stored_beyond_today_s_bounds_names_its_options_set(store: Store, lexicon,
                                                                      library,
                                                                      tmp_path: Path) -> None:
    """An earlier fapreview's length factor of 20 makes no rule set of today's: the export says
    the request's options made it, with no digest, and why (the rest is exported as ever)."""
    from fapreview.review.export import export
    store.add_result(generate(Request("depressed", options=Options(samples=1)), lexicon, library),
                     "anna")
    stored = store.result(1).request.as_dict()
    stored["options"]["length_factor"] = 20
    conn = raw_connection(store)
    try:
        sql = "UPDATE requests SET request = ? WHERE id = 1"
        conn.execute(sql if store.engine == "sqlite" else sql.replace("?", "%s"),
                     (json.dumps(stored),))
    finally:
        conn.close()
    store.record_verdict("anna", 1, "approve")
    export(store, tmp_path / "out")
    made = json.loads((tmp_path / "out" / "profiles.json").read_text("utf-8"))["profiles"][0]
    assert made["provenance"]["rules"]["name"] == "options"
    assert made["provenance"]["rules"]["digest"] is None
    assert "length_factor must be a number" in made["provenance"]["rules"]["why"]
