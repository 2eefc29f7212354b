"""The wheel's label placement (Qt-free): no two labels overlap, none covers another dot, all stay
inside the wheel's area, for any points and sizes (hypothesis); a lone label sits right of its
dot."""

from __future__ import annotations

from hypothesis import given, strategies as st

from fapreview.app.model.label_layout import Box, dot_box, place_labels

BOUNDS = Box(0, 0, 300, 300)


def test_a_lone_label_sits_right_of_its_dot():
    (placed,) = place_labels([(40, 12)], [(100, 100, 3)], BOUNDS)
    assert placed == (Box(106, 94, 40, 12), False)


def test_crowded_words_are_spread_out():
    # anger, fear and three words within a few pixels, as on the form's wheel
    dots = [(72, 243, 4.5), (104, 240, 6), (79, 278, 3), (80, 296 - 10, 3), (100, 272, 3)]
    sizes = [(36, 13), (26, 13), (44, 12), (52, 12), (60, 12)]
    placed = place_labels(sizes, dots, BOUNDS)
    boxes = [p[0] for p in placed if p is not None]
    assert len(boxes) == len(placed)
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[:i])


LABELS = st.lists(st.tuples(st.floats(10, 290), st.floats(10, 290), st.floats(1, 6),
                            st.floats(8, 70), st.floats(8, 16)), max_size=25)


@given(LABELS)
def test_placed_labels_never_overlap_nor_cover_a_dot(labels):
    dots = [(x, y, r) for x, y, r, _, _ in labels]
    placed = place_labels([(w, h) for *_, w, h in labels], dots, BOUNDS)
    boxes = [(i, p[0]) for i, p in enumerate(placed) if p is not None]
    for n, (i, a) in enumerate(boxes):
        assert a.inside(BOUNDS)
        assert not any(a.overlaps(b) for _, b in boxes[:n])
        assert not any(a.overlaps(dot_box(*d)) for j, d in enumerate(dots) if j != i)
    if len(labels) <= 6 and all(abs(a[0] - b[0]) + abs(a[1] - b[1]) > 200
                                for k, a in enumerate(labels) for b in labels[:k]):
        assert all(p is not None for p in placed)  # far apart: every label finds a place
