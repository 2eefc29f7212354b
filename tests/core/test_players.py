"""The player targets (core.players, core.fapfile): what Xface, Greta and VREng do with a file,
against expectations computed by hand from the rules (reference mpeg4.md 1 and 4.2), and the
property that Xface, applying its partner rule to an xface file, shows what fapreview rendered."""

from __future__ import annotations

import pytest
from hypothesis import given, strategies as st

from fapreview.core.errors import FapFileError, PlayerError
from fapreview.core.fapfile import (format_frames, format_sequence, format_static, header_line,
                                    parse_fap)
from fapreview.core.faps import LOW_LEVEL, UNIDIRECTIONAL
from fapreview.core.players import (XFACE_ZERO, filled_by_xface, shown_by, xface_applies,
                                    xface_file_values)
from fapreview.core.values import BOUNDS

#: A frame with every kind of case: 4 set and 51 absent (filled both ways), 5 set and 52 present
#: as 0 (overwritten), 8 and 55 both set (left alone), 12 set and 59 absent (one way: filled),
#: 60 set and 13 absent (one way: 13 is NOT filled from 60), 10 absent and 57 set (filled back),
#: open_jaw (no partner).
VALUES = {3: 164, 4: 100, 5: -60, 52: 0, 8: 10, 55: 20, 12: 30, 60: 40, 57: -25}
#: What Xface applies, by hand: 51 := 4, 52 := 5, 59 := 12, 10 := 57; 13 stays 0.
XFACE_SHOWS = {3: 164, 4: 100, 51: 100, 5: -60, 52: -60, 8: 10, 55: 20, 12: 30, 59: 30,
               60: 40, 57: -25, 10: -25}


def mask_of(faps: list[int]) -> str:
    return " ".join("1" if n in faps else "0" for n in range(1, 69))


def test_xface_rule_by_hand() -> None:
    assert xface_applies(VALUES) == XFACE_SHOWS
    assert filled_by_xface(VALUES) == {51: 4, 52: 5, 59: 12, 10: 57}
    assert shown_by("xface", VALUES) == XFACE_SHOWS
    assert shown_by("generic", VALUES) == VALUES == shown_by("greta", VALUES)


def test_generic_file_is_unchanged_and_xface_would_fill_it() -> None:
    text = format_static("x", VALUES)
    faps = sorted(VALUES)  # 52 is present with 0: the generic file keeps it as given
    assert text.splitlines() == ["2.1 x 25 1", mask_of(faps),
                                 "0 164 100 -60 10 30 0 20 -25 40"]
    assert xface_applies(parse_fap(text).frames[0].values) == XFACE_SHOWS


def test_xface_file_by_hand() -> None:
    text = format_static("x", VALUES, player="xface")
    faps = [3, 4, 5, 8, 10, 12, 51, 52, 55, 57, 59, 60]
    # 10, 51, 52 and 59 are written as Xface's zero; 13 is not written (60 does not fill it)
    assert text.splitlines() == [
        "2.1 x 25 1", mask_of(faps),
        "0 164 100 -60 10 1e-30 30 1e-30 1e-30 20 -25 1e-30 40"]
    read = parse_fap(text, player="xface").frames[0].values
    assert read == {3: 164, 4: 100, 5: -60, 8: 10, 10: XFACE_ZERO, 12: 30, 51: XFACE_ZERO,
                    52: XFACE_ZERO, 55: 20, 57: -25, 59: XFACE_ZERO, 60: 40}
    assert xface_applies(read) == read  # nothing left for Xface to fill
    assert shown_by("xface", read) == {**VALUES, 10: 0, 51: 0, 52: 0, 59: 0}


def test_xface_file_of_an_expression_without_lips_is_the_generic_file() -> None:
    brows = {31: 200, 32: 190, 3: 120}
    assert format_static("b", brows, player="xface") == format_static("b", brows)


def test_xface_file_guards_each_frame_of_an_animation() -> None:
    # onset 0.2 s at 10 fps: 2 frames, envelope 0, 0.5; then the apex; offset 0
    text = format_sequence("a", {5: 3, 52: 1}, fps=10, onset=0.2, apex=0.1, offset=0.0,
                           player="xface")
    frames = [f.values for f in parse_fap(text, player="xface").frames]
    # frame 0: both 0 (nothing to fill); frame 1: 5 -> 2 (1.5 rounded away), 52 -> 1 (0.5 away)
    assert frames == [{5: 0, 52: 0}, {5: 2, 52: 1}, {5: 3, 52: 1}]
    text = format_sequence("a", {5: 3, 52: 1}, fps=10, onset=0.4, apex=0.1, offset=0.0,
                           player="xface")
    frames = [f.values for f in parse_fap(text, player="xface").frames]
    # envelope 0, .25, .5, .75: 52 is 0.25 -> 0 while 5 is 0.75 -> 1: guarded in that frame
    assert frames[1] == {5: 1, 52: XFACE_ZERO} and frames[2] == {5: 2, 52: 1}


def test_generic_reading_refuses_the_decimals_only_xface_reads() -> None:
    text = format_static("x", {5: 7}, player="xface")
    with pytest.raises(FapFileError, match="not an integer .a file for Xface"):
        parse_fap(text)
    assert parse_fap(text, player="xface").frames[0].values == {5: 7, 52: XFACE_ZERO}


def test_greta_target_refuses_another_frame_rate() -> None:
    with pytest.raises(PlayerError, match="Greta plays every .fap file at 25 fps") as info:
        format_static("g", {3: 100}, fps=30, player="greta")
    assert "1.20 times as long" in str(info.value) and "--" not in str(info.value)
    assert format_static("g", {3: 100}, player="greta") == format_static("g", {3: 100})
    with pytest.raises(PlayerError, match="unknown player 'vreng'"):
        format_static("g", {3: 100}, player="vreng")  # type: ignore[arg-type]


def test_vreng_frame_count_in_16_bits() -> None:
    assert len(parse_fap(format_frames("v", [{3: 1}] * 65_535, fps=1000)).frames) == 65_535
    with pytest.raises(PlayerError, match="65536 frames: VREng keeps .* at most 65535"):
        format_frames("v", [{3: 1}] * 65_536, fps=1000)
    # 60 + 60 + 0 s at 1000 fps: the longest Timing, refused before a line is written
    with pytest.raises(PlayerError, match="120000 frames"):
        format_sequence("v", {3: 1}, fps=1000, onset=60, apex=60, offset=0)


def test_headers_fit_vreng_and_long_names_stay_distinct() -> None:
    """VREng reads the header into 80 bytes: 78 characters, its newline and the terminator. At
    the longest fields a file can have (1000 fps, 65,535 frames), long names are cut to fit
    exactly and stay distinct; the writer puts that header on the file's first line."""
    long = "a" * 100
    names = [f"{long}_anger{k}+disgust{m}_sample1" for k in (0, 1) for m in (0, 1)]
    headers = [header_line(n, 1000, 65_535) for n in names]
    assert [len(h) for h in headers] == [78] * 4  # cut to the last character
    assert all(h.startswith("2.1 aaaa") and h.endswith(" 1000 65535") for h in headers)
    assert len(set(headers)) == 4
    assert format_frames(names[0], [{3: 1}] * 3, fps=1000).split("\n", 1)[0] == \
        header_line(names[0], 1000, 3)
    assert format_static("depressed s0", {3: 1}).startswith("2.1 depressed_s0 25 1\n")
    head = format_static("très inquiet_fear0+sadness0_sample1", {3: 1}).split("\n", 1)[0]
    assert head == "2.1 tres_inquiet_fear0+sadness0_sample1 25 1" and head.isascii()


LIP_FAPS = [4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60]
VALUES_MAPS = st.dictionaries(
    st.sampled_from(LIP_FAPS + [3, 19, 31, 48]),
    st.integers(-600, 600) | st.just(0), max_size=12).map(
    lambda d: {f: min(abs(v) if f in UNIDIRECTIONAL else v, BOUNDS[f]) for f, v in d.items()})


@given(VALUES_MAPS, st.booleans())
def test_xface_shows_what_fapreview_rendered(values: dict[int, int], animated: bool) -> None:
    """For every values map: Xface's rule applied to the xface file's values gives what fapreview
    rendered (each FAP's value, absent = 0), with Xface's zero (1e-30) where fapreview drew 0."""
    if not values:
        values = {3: 1}
    text = (format_sequence("p", values, fps=10, onset=0.3, apex=0.1, offset=0.2, player="xface")
            if animated else format_static("p", values, player="xface"))
    from fapreview.core.animation import Timing
    rendered = Timing(10, 0.3, 0.1, 0.2).frames(values) if animated else [values]
    for frame, drawn in zip(parse_fap(text, player="xface").frames, rendered, strict=True):
        shown = xface_applies(frame.values)
        for fap in set(shown) | set(drawn):
            if drawn.get(fap, 0) == 0:
                assert shown.get(fap, 0) in (0, XFACE_ZERO), (fap, drawn, shown)
            else:
                assert shown[fap] == drawn[fap], (fap, drawn, shown)
        assert {f: v for f, v in shown_by("xface", frame.values).items() if v} == \
            {f: v for f, v in drawn.items() if v}


def test_xface_file_values_never_touch_a_nonzero_value() -> None:
    for fap in LOW_LEVEL:
        assert xface_file_values({fap: 5})[fap] == 5
