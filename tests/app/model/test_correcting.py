"""Corrections without Qt: opening the editor on the sample on screen or on a library profile,
storing through the store port (a hand-written port over the real store that records the calls,
and the real store's revisions), refusing bad input with nothing stored, the lineage line, the
context faces beside a candidate and the compare grid's arrow keys and difference maps."""

from __future__ import annotations

import pytest

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.compare import ComparePages
from fapreview.app.model.context import context_faces
from fapreview.app.model.controller import ReviewController
from fapreview.app.model.correcting import Corrections
from fapreview.app.model.ports import LineageStep, RenderKey
from fapreview.core.correction import CorrectionError, FapChange
from fapreview.core.errors import FapreviewError
from fapreview.core.library import Library
from fapreview.core.profile import centre_value
from fapreview.core.review_terms import Target


class Revising(StoreAdapter):
    """The real store with the revision calls recorded; a revision "makes" the candidate the
    test names, and the lineage is what the test sets."""

    def __init__(self, store) -> None:
        super().__init__(store)
        self.calls: list[tuple] = []
        self.new_id = None
        self.steps: dict = {}

    def revise(self, reviewer, target, correction, *, samples, seed, sigma_divisor):
        self.calls.append(("revise", reviewer, target, correction, samples, seed, sigma_divisor))
        return self.new_id

    def lineage(self, candidate_id):
        self.calls.append(("lineage", candidate_id))
        return self.steps.get(candidate_id, [LineageStep(candidate_id)])

    def correct_archetype(self, reviewer, profile, correction):
        self.calls.append(("archetype", reviewer, profile.name, correction))
        return f"{profile.name}-corrected"


@pytest.fixture
def revising(controller):
    port = Revising(controller.store.store)
    controller.store = port
    return port


def test_a_revision_of_the_sample_on_screen_is_stored_through_the_port(controller, revising):
    c = controller
    fixes = Corrections(c)
    editor = fixes.for_current()
    assert editor.source.target == c.current_target and editor.edits_values
    assert editor.source.label.endswith("sample 1")
    fap = sorted(editor.ranges)[0]
    lo, hi = editor.ranges[fap]
    editor.set_range(fap, lo, hi + 40)
    with pytest.raises(CorrectionError, match="needs a reason"):
        fixes.save(editor)
    assert revising.calls == []  # nothing stored
    editor.set_reason("wider")
    revising.new_id = c.items[2].id
    assert fixes.save(editor) == c.items[2].id
    (kind, who, target, correction, samples, seed, sigma), = revising.calls
    assert (kind, who, samples, seed, sigma) == ("revise", "rev", 3, None, 6.0)
    assert target == editor.source.target and dict(correction.ranges) == {fap: (lo, hi + 40)}
    assert c.current_candidate.id == c.items[2].id  # moved to the new candidate


def test_nothing_changed_and_no_reviewer_are_refused(controller, revising):
    c = controller
    fixes = Corrections(c)
    editor = fixes.for_current()
    editor.set_reason("looks fine")
    with pytest.raises(CorrectionError, match="changes nothing"):
        fixes.save(editor)
    c.reviewer = None
    with pytest.raises(FapreviewError, match="choose a reviewer"):
        fixes.save(editor)
    assert revising.calls == []


def test_an_archetype_correction_reloads_the_library(controller, revising, library):
    loads: list[int] = []

    def load() -> Library:
        loads.append(1)
        return library
    controller.load_library = load
    heard: list[set[str]] = []
    controller.subscribe(heard.append)
    fixes = Corrections(controller)
    assert "sadness-0" in fixes.profile_names()
    editor = fixes.for_profile("sadness-0")
    assert not editor.edits_values and editor.source.kind == "archetype"
    fap = sorted(editor.ranges)[0]
    editor.drop(fap)
    editor.set_reason("eyes should close")
    assert fixes.save(editor) == "sadness-0-corrected"
    assert revising.calls[0][:3] == ("archetype", "rev", "sadness-0")
    assert revising.calls[0][3].drop == frozenset({fap})
    assert loads == [1] and {"library"} in heard
    with pytest.raises(FapreviewError, match="no profile 'nope'"):
        fixes.for_profile("nope")


def test_the_real_store_stores_the_revision_and_its_lineage(controller):
    c = controller
    fixes = Corrections(c)
    fixes.seed = 5
    editor = fixes.for_current()
    parent, target = c.current_candidate, c.current_target
    fap = sorted(editor.ranges)[0]
    lo, hi = editor.ranges[fap]
    editor.set_range(fap, lo, hi + 10)
    editor.set_value(fap, hi + 5)
    editor.set_reason("a little more")
    before = len(c.items)
    new_id = fixes.save(editor)
    assert len(c.items) == before + 1 and c.current_target == (new_id, 0)
    new = c.current_candidate
    assert dict(new.faps) == {**dict(parent.faps), fap: (lo, hi + 10)}
    # the edited sample first (its other values as on screen), then as many fresh ones as the
    # parent has samples
    assert dict(new.samples[0].values) == {**dict(c.plan.sample_values(target)), fap: hi + 5}
    assert len(new.samples) == 1 + len(parent.samples) and new.parents == parent.parents
    assert fixes.lineage_text(new) == f"revision 1 of {parent.key}: by rev, 'a little more'"
    steps = fixes.lineage(new_id)
    assert [(s.candidate_id, s.parent_id, s.reviewer) for s in steps] == [
        (parent.id, None, None), (new_id, parent.id, "rev")]
    assert [(ch.fap, ch.before, ch.after) for ch in steps[1].changes] == [(fap, (lo, hi), (lo, hi + 10))]
    assert fixes.lineage_text(parent) == "" and c.candidate(parent.id).faps == parent.faps


def test_the_lineage_line(controller, revising):
    c = controller
    root, mid, last = c.items[0], c.items[1], c.items[2]
    change = FapChange(19, (-200, -50), (-250, -50))
    revising.steps[last.id] = [LineageStep(root.id),
                               LineageStep(mid.id, root.id, "bo", "2024-05-01 10:00", "brows"),
                               LineageStep(last.id, mid.id, "anna", "2024-05-02 09:00",
                                           "eyes should close", (change,))]
    fixes = Corrections(c)
    assert fixes.lineage_text(last) == f"revision 2 of {root.key}: by anna, 'eyes should close'"
    assert fixes.lineage_text(root) == ""
    detail = fixes.lineage_detail(revising.steps[last.id])
    assert "revision 2 by anna at 2024-05-02 09:00: eyes should close" in detail
    assert "FAP 19 (" in detail


def test_a_lineage_is_read_once_per_candidate_not_at_every_move(controller, revising):
    """A stored candidate's lineage never changes: moving back and forth reads it once."""
    c = controller
    fixes = Corrections(c)
    first, second = c.items[0], c.items[1]
    for cand in (first, second, first, second, first):
        fixes.lineage_text(cand)
    assert [call for call in revising.calls if call[0] == "lineage"] == [
        ("lineage", first.id), ("lineage", second.id)]
    c.store = Revising(revising.store)  # another database: read from it
    fixes.lineage(first.id)
    assert c.store.calls == [("lineage", first.id)]


def test_context_faces_are_neutral_and_the_parents_at_their_centres(controller, library):
    cand = controller.current_candidate
    faces = context_faces(cand, library, "front")
    assert faces[0].key == RenderKey.neutral("front", 256)
    assert [f.caption for f in faces[1:]] == [f"{n} (centres)" for n in cand.parents]
    parent = next(p for p in library.all_profiles() if p.name == cand.parents[0])
    assert faces[1].key is not None
    assert dict(faces[1].key.values) == {f: centre_value(r) for f, r in parent.faps.items()}
    assert len(cand.parents) == 2 and cand.pair == (parent.archetype, cand.pair[1])
    other = context_faces(cand, type(library)([parent]), "three-quarter")
    assert other[2].key is None and "not in this library" in other[2].caption
    assert context_faces(None, library, "front")[1:] == []


def test_compare_arrows_move_within_the_candidate(controller):
    c = controller
    pages = ComparePages(c, rows=1, cols=2)
    cand = c.current_candidate
    assert pages.neighbour(0, 1) == (cand.id, 1)
    assert pages.neighbour(1, 0) == (cand.id, 2)  # one row down of a 1x2 grid
    assert pages.neighbour(0, -1) is None and pages.neighbour(2, 0) is None
    target = c.current_target
    key = pages.difference_from_centres_key(target)
    assert key is not None
    assert (key.mode, key.size, key.sample_id) == ("difference", pages.cell_size, None)
    assert dict(key.values) == dict(cand.samples[0].values)
    assert dict(key.base) == {f: centre_value(r) for f, r in cand.faps.items()}
    assert pages.difference_from_centres_key(Target(cand.id)) is None
    assert pages.toggle_difference(target) and pages.cells()[0].difference
    assert pages.keys()[0] == key and pages.cells()[1].key == c.plan.key_for(Target(cand.id, 1), size=pages.cell_size)
    assert not pages.toggle_difference(target) and pages.keys()[0].mode == "plain"
    assert not pages.toggle_difference(Target(cand.id))


def test_reload_library_without_a_loader_keeps_the_library(store, lexicon, library):
    c = ReviewController(lexicon, library, store, "rev")
    c.reload_library()
    assert c.library is library
