"""Issue #13, "Bad input never gets in": the `.fap` reader and writer follow one set of rules (the
bound of every FAP value, the writer's frame rate, FAP 1 and 2 sub-fields, no blank lines)."""

from __future__ import annotations

import pytest

from bad_input_helpers import MASK3
from fapreview.core.errors import FapFileError, FapreviewError
from fapreview.core.fapfile import format_static, parse_fap, read_fap

@pytest.mark.parametrize("value", ["2147483648", "100000000000000000000000", "8641"])
def test_a_fap_file_value_beyond_the_bound_is_refused(value):
    with pytest.raises(FapFileError, match="bound") as info:
        parse_fap(f"2.1 x 25 1\n{MASK3}\n0 {value}\n", "big.fap")
    assert info.value.line == 3


@pytest.mark.parametrize("values", [{3: 10**23}, {31: -7201}, {29: 9000}])
def test_the_writer_refuses_what_the_reader_refuses(values):
    with pytest.raises(FapFileError, match="bound"):
        format_static("x", values)


def test_an_endless_stream_is_refused_before_it_is_read():
    with pytest.raises(FapreviewError, match="/dev/zero: cannot read the .fap file: it is a device"):
        read_fap("/dev/zero")


# ----------------------------------------------------------- 12 and 18. .fap headers and FAP 1-2
@pytest.mark.parametrize("header, match", [
    ("nan x 25 1", "version"), ("inf x 25 1", "version"), ("2.1.3 x 25 1", "version"),
    ("2.1 x 29.97 1", "frame rate"), ("2.1 x 1e300 1", "frame rate"), ("2.1 x 0 1", "frame rate"),
    ("2.1 x 1001 1", "frame rate"), ("2.1 x 25 99999999", "at most"),
])
def test_a_fap_header_follows_the_writers_rules(header, match):
    with pytest.raises(FapFileError, match=match) as info:
        parse_fap(f"{header}\n{MASK3}\n0 100\n", "h.fap")
    assert info.value.line == 1


@pytest.mark.parametrize("tail, line", [("\n", 4), ("\n\n\n", 4), ("   \n", 4)])
def test_blank_lines_at_the_end_name_their_line(tail, line):
    with pytest.raises(FapFileError, match="blank line at the end") as info:
        parse_fap(f"2.1 x 25 1\n{MASK3}\n0 100\n{tail}", "b.fap")
    assert info.value.line == line


@pytest.mark.parametrize("fields", ["15 0 0 0", "0 0 64 0", "0 0 0 2"])
def test_viseme_subfields_are_in_range(fields):
    mask = " ".join(["1"] + ["0"] * 67)
    with pytest.raises(FapFileError, match="viseme"):
        parse_fap(f"2.1 x 25 1\n{mask}\n0 {fields}\n", "v.fap")


def test_unicode_digits_are_not_fap_values():
    with pytest.raises(FapFileError, match="not an integer"):
        parse_fap(f"2.1 x 25 1\n{MASK3}\n0 \u0661\u0662\n", "u.fap")
