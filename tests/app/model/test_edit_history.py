"""The correction editor's own undo (Ctrl+Z in the Correct tab), Qt absent: each edit taken back
newest first, a run of edits of one field (a slider dragged, a bound typed) as one step, an undo
ending that run, Revert undone like any edit."""

from __future__ import annotations

from fapreview.app.model.editor import Editor, EditSource
from fapreview.core.review_terms import Target

FAPS = {3: (100, 300), 19: (-200, -50), 31: (20, 90)}
SAMPLE = {3: 250, 19: -100, 31: 60}


def editor() -> Editor:
    return Editor(EditSource("candidate", "depressed · fear0+sadness0, sample 1", FAPS, SAMPLE,
                             Target(4, 0)))


def state(e: Editor) -> tuple[dict, dict, set]:
    return dict(e.ranges), dict(e.values), set(e.edited)


def test_each_edit_is_undone_newest_first_and_a_drag_is_one_step():
    e = editor()
    start = state(e)
    for hi in range(300, 150, -10):  # a handle dragged: fifteen ranges, one step
        e.set_range(3, 100, hi)
    after_drag = state(e)
    assert after_drag[0][3] == (100, 160) and after_drag[1][3] == 160 and 3 in after_drag[2]
    e.set_value(31, 80)
    e.set_value(31, 85)  # the same field again: the same step
    e.add(5)
    e.drop(19)
    assert e.undo() == "dropping FAP 19 (close_t_l_eyelid)" and 19 in e.ranges
    assert e.undo() == "adding FAP 5 (raise_b_midlip)" and 5 not in e.ranges
    assert e.undo() == "the value of FAP 31 (raise_l_i_eyebrow)" and e.values[31] == 60
    assert state(e) == after_drag
    assert e.undo() == "the range of FAP 3 (open_jaw)"
    assert state(e) == start
    assert e.undo() is None and state(e) == start


def test_an_undo_ends_the_run_and_revert_is_an_edit():
    e = editor()
    e.set_range(3, 100, 280)
    e.undo()
    e.set_range(3, 100, 270)
    e.set_range(3, 100, 260)  # one run, after the undo
    e.revert()
    assert e.ranges == FAPS
    assert e.undo() == "Revert" and e.ranges[3] == (100, 260)
    assert e.undo() == "the range of FAP 3 (open_jaw)" and e.ranges == FAPS
    assert e.undo() is None
    e.drop(42)  # not in the profile: nothing changes, nothing to undo
    assert e.undo() is None
