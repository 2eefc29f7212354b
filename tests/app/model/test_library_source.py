"""The library the app uses, without Qt: the files it started with plus the profiles corrected in
the open database. A library profile corrected in the editor and saved is stored by the real
store, is then in the controller's library (the request form's pairs, the editor's list) and is
used by generate; another database brings its own corrections, or none."""

from __future__ import annotations

from functools import partial

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.controller import ReviewController
from fapreview.app.model.correcting import Corrections
from fapreview.app.model.library_source import LibrarySource
from fapreview.core.generate import Options, Request


def test_a_corrected_archetype_joins_the_library_and_generate_uses_it(store, lexicon, library,
                                                                     tmp_path):
    c = ReviewController(lexicon, library, store, "rev")
    c.load_library = LibrarySource(library, lambda: c.store)
    heard: list[set[str]] = []
    c.subscribe(heard.append)
    fixes = Corrections(c)
    editor = fixes.for_profile("sadness-0")
    for fap in (19, 20):
        editor.set_range(fap, 20, 120)  # the lids droop instead of opening
    editor.set_reason("the lids should droop")
    assert fixes.save(editor) == "sadness-0.r1"
    assert {"library"} in heard and "sadness-0.r1" in c.library  # a new emotion of the form's pairs
    made = c.library.profiles_of("sadness-0.r1")[0]
    assert (made.faps[19], made.faps[20], made.provenance["source"]) == (
        (20, 120), (20, 120), "corrected by rev from sadness-0: the lids should droop")
    assert "sadness-0.r1" in fixes.profile_names() and "sadness-0.r1" not in library  # (the files')
    new = c.generate(Request("depressed", pair=("fear", "sadness-0.r1"), options=Options(samples=1)))
    assert [cand.key for cand in new] == ["fear0+sadness-0.r10", "fear1+sadness-0.r10"]
    assert new[0].parents == ("fear-0", "sadness-0.r1") and 19 not in new[0].faps  # rule 3: signs differ
    again = fixes.for_profile("sadness-0.r1")  # a corrected profile is corrected in turn
    again.drop(31)
    again.set_reason("no brow")
    assert fixes.save(again) == "sadness-0.r2"
    other = StoreAdapter.open(tmp_path / "other.sqlite3")
    c.set_store(other)  # another database: its own corrections (none)
    assert "sadness-0.r1" not in c.library and set(c.library) == set(library)
    c.close()


def test_another_window_hears_of_a_corrected_profile(store, db_path, lexicon, library):
    ours = ReviewController(lexicon, library, store, "rev")
    theirs = ReviewController(lexicon, library, StoreAdapter.open(db_path), "eve")
    for c in (ours, theirs):
        c.load_library = LibrarySource(library, partial(getattr, c, "store"))
    fixes = Corrections(ours)
    editor = fixes.for_profile("fear-0")
    editor.drop(3)
    editor.set_reason("no jaw")
    assert fixes.save(editor) == "fear-0.r1"
    assert "fear-0.r1" not in theirs.library
    assert theirs.sync() and "fear-0.r1" in theirs.library  # as the window's timer does
    theirs.close()

