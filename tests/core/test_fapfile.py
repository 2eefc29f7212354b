"""`.fap` writing and strict reading (reference mpeg4.md 4.4)."""

import pytest
from hypothesis import given, strategies as st

from fapreview.core.animation import Timing
from fapreview.core.errors import FapFileError
from fapreview.core.fapfile import (format_sequence, format_static, parse_fap, read_fap,
                                    write_text_atomic)
from fapreview.core.faps import LOW_LEVEL, UNIDIRECTIONAL
from fapreview.core.values import BOUNDS

from pathlib import Path

DATA = Path(__file__).parent / "data"
GOLDEN_VALUES = {3: 164, 5: -57, 19: -383, 20: -351, 21: -351, 22: -423, 31: 219, 32: 230}


def test_static_matches_golden_file():
    # The golden file was written by hand from mpeg4.md 4.4: header, 68 flags, frame 0 + values.
    text = format_static("depressed s0", GOLDEN_VALUES)
    assert text == (DATA / "golden_static.fap").read_text()
    lines = text.splitlines()
    assert lines[0] == "2.1 depressed_s0 25 1"
    flags = lines[1].split()
    assert len(flags) == 68 and flags[0] == flags[1] == "0"
    assert [i + 1 for i, f in enumerate(flags) if f == "1"] == sorted(GOLDEN_VALUES)
    assert "\r" not in text and text.endswith("\n") and "#" not in text


def test_golden_file_reads_back():
    seq = read_fap(DATA / "golden_static.fap")
    assert seq.version == "2.1" and seq.fps == 25 and len(seq.frames) == 1
    assert dict(seq.frames[0].values) == GOLDEN_VALUES


def test_sequence_onset_apex_offset():
    values = {3: 400, 31: -200}
    seq = parse_fap(format_sequence("fear", values, fps=10, onset=0.5, apex=0.3, offset=0.4))
    assert len(seq.frames) == 5 + 3 + 4
    assert [f.number for f in seq.frames] == list(range(12))
    assert dict(seq.frames[0].values) == {3: 0, 31: 0}          # starts neutral
    assert dict(seq.frames[5].values) == values                 # apex
    assert dict(seq.frames[7].values) == values
    assert dict(seq.frames[-1].values) == {3: 0, 31: 0}         # back to neutral
    opening = [f.values[3] for f in seq.frames[:6]]
    assert opening == sorted(opening)                            # monotonic onset
    # 0.5 s at 25 fps is 12.5 frames, rounded half away from zero to 13: frame 12 is 12/13 up
    assert Timing(25, 0.5, 1.0, 0.5).envelope()[12] == pytest.approx(12 / 13)
    assert len(Timing(25, 0.5, 1.0, 0.5).envelope()) == 13 + 25 + 13


@given(st.dictionaries(st.sampled_from(LOW_LEVEL), st.integers(-5000, 5000), min_size=1))
def test_round_trip(values):
    values = {k: (abs(v) if k in UNIDIRECTIONAL else v) for k, v in values.items()}
    values = {k: max(-BOUNDS[k], min(v, BOUNDS[k])) for k, v in values.items()}  # issue #13
    assert dict(parse_fap(format_static("x", values)).frames[0].values) == values


def test_accepts_comments_before_header_crlf_and_high_level_subfields():
    mask = ["0"] * 68
    mask[0] = mask[1] = mask[2] = "1"  # viseme (4 ints), expression (6 ints), open_jaw
    text = "# made by hand\r\n# second comment\r\n2.1 hl 25 1\r\n" + " ".join(mask) + \
        " \r\n0 1 2 32 0 1 40 0 0 1 0 300\r\n"
    seq = parse_fap(text)
    frame = seq.frames[0]
    assert frame.high_level == {1: (1, 2, 32, 0), 2: (1, 40, 0, 0, 1, 0)}
    assert dict(frame.values) == {3: 300}


def _good(frames=1):
    return format_static("x", {3: 100, 31: 50}) if frames == 1 else \
        format_sequence("x", {3: 100}, fps=2, onset=0.5, apex=0.5, offset=0.5)


def _lines(text):
    return text.splitlines()


MASK = " ".join(["0", "0", "1"] + ["0"] * 27 + ["1"] + ["0"] * 37)


@pytest.mark.parametrize("text, line, message", [
    ("", None, "empty"),
    ("# only a comment\n", None, "empty"),
    ("2.1 x 25\n", 1, "header"),
    ("2.1 x fast 1\n" + MASK + "\n0 1 2\n", 1, "frame rate"),
    ("2.1 x 25 one\n" + MASK + "\n0 1 2\n", 1, "frame count"),
    ("2.1 x 25 1\n" + MASK.rsplit(" ", 1)[0] + "\n0 1 2\n", 2, "68 flags"),
    ("2.1 x 25 1\n" + MASK.replace("1", "2", 1) + "\n0 1 2\n", 2, "0 or 1"),
    ("2.1 x 25 1\n" + MASK + "\n0 1\n", 3, "values stop"),
    ("2.1 x 25 1\n" + MASK + "\n0 1 2 3\n", 3, "more values"),
    ("2.1 x 25 1\n" + MASK + "\n0 1.5 2\n", 3, "not an integer"),
    ("2.1 x 25 1\n" + MASK + "\n1 1 2\n", 3, "frame number 1, expected 0"),
    ("2.1 x 25 2\n" + MASK + "\n0 1 2\n", 1, "header says 2 frames"),
    ("2.1 x 25 2\n" + MASK + "\n0 1 2\n\n" + MASK + "\n1 1 2\n", 4, "blank line"),
    ("2.1 x 25 2\n" + MASK + "\n0 1 2\n# hi\n" + MASK + "\n1 1 2\n", 4, "comment after"),
    ("2.1 x 25 1\n" + MASK + "\n", 2, "value line is missing"),
    ("2.1 x 25 1\n" + MASK + "\n0 -5 2\n", 3, "unidirectional"),
])
def test_malformed_files_name_the_line(text, line, message):
    with pytest.raises(FapFileError, match=message) as info:
        parse_fap(text, "bad.fap")
    assert info.value.line == line
    assert str(info.value).startswith("bad.fap" + (f":{line}" if line else ""))


def test_non_ascii_and_missing_files(tmp_path):
    bad = tmp_path / "bad.fap"
    bad.write_bytes(b"2.1 x 25 1\n\xff\n")
    with pytest.raises(FapFileError, match="ASCII") as info:
        read_fap(bad)
    assert info.value.line == 2
    with pytest.raises(FapFileError, match="cannot read"):
        read_fap(tmp_path / "missing.fap")


def test_writer_refuses_what_players_cannot_read():
    with pytest.raises(FapFileError, match="not an integer"):
        format_static("x", {3: 1.5})  # type: ignore[dict-item]  # what is refused
    with pytest.raises(FapFileError, match="high level"):
        format_static("x", {2: 1})
    with pytest.raises(FapFileError, match="fps"):
        format_static("x", {3: 1}, fps=0)
    with pytest.raises(FapFileError, match="does not exist"):
        format_static("x", {69: 1})


def test_header_name_is_one_short_token():
    text = format_static("a name with spaces and " + "x" * 200, {3: 1})
    header = _lines(text)[0]
    assert len(header.split()) == 4 and len(header) < 80


def test_atomic_write_leaves_no_temporary_file(tmp_path):
    target = tmp_path / "a.fap"
    write_text_atomic(target, _good())
    assert [p.name for p in tmp_path.iterdir()] == ["a.fap"]
    with pytest.raises(UnicodeEncodeError):
        write_text_atomic(target, "caf\u00e9")
    assert target.read_text() == _good()  # the old file survives a failed write
    assert [p.name for p in tmp_path.iterdir()] == ["a.fap"]
