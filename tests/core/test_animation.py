"""The onset-apex-offset timing: hand-computed frames, and the same frames in the `.fap` writer."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fapreview.core.animation import Timing, TimingError
from fapreview.core.errors import FapFileError
from fapreview.core.fapfile import format_sequence, parse_fap
from fapreview.core.faps import UNIDIRECTIONAL


def test_frames_by_hand():
    t = Timing(fps=4, onset=0.5, apex=0.25, offset=0.5)  # 2 up, 1 held, 2 down
    assert t.phase_frames == (2, 1, 2)
    assert t.envelope() == [0.0, 0.5, 1.0, 0.5, 0.0]
    assert t.frames({3: 301, 5: -150}) == [
        {3: 0, 5: 0}, {3: 151, 5: -75}, {3: 301, 5: -150}, {3: 151, 5: -75}, {3: 0, 5: 0}]
    assert t.apex_frame == 2 and t.n_frames == 5 and t.seconds(2) == 0.5


def test_the_apex_is_always_shown():
    assert Timing(fps=25, onset=0, apex=0, offset=0).envelope() == [1.0]


@pytest.mark.parametrize("kw", [{"fps": 0}, {"fps": 29.97}, {"fps": True}, {"fps": 1001},
                                {"onset": -1}, {"apex": float("nan")}, {"offset": 61}])
def test_impossible_timings_are_refused(kw):
    with pytest.raises(TimingError, match="^(the frame rate|onset|apex|offset)"):
        Timing(**kw)


@given(st.dictionaries(st.integers(3, 68), st.integers(-1000, 1000), min_size=1, max_size=8),
       st.integers(1, 60), st.floats(0, 2), st.floats(0, 2), st.floats(0, 2))
def test_the_animated_fap_file_holds_exactly_the_timing_frames(values, fps, onset, apex, offset):
    values = {f: abs(v) if f in UNIDIRECTIONAL else v for f, v in values.items()}
    timing = Timing(fps, onset, apex, offset)
    seq = parse_fap(format_sequence("x", values, fps, onset, apex, offset))
    assert [dict(f.values) for f in seq.frames] == timing.frames(values)


def test_the_writer_refuses_what_the_reader_refuses():
    with pytest.raises(FapFileError, match="unidirectional"):
        format_sequence("x", {3: -1}, 25)
