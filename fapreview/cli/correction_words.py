"""The command line's words for a correction: ``--set FAP=LO:HI``, ``--value FAP=V``, ``--drop FAP``
and ``-m REASON``, where FAP is a number or a name (``open_jaw=100:300``).

The words and their messages belong here, not in the core: the core's
:class:`~fapreview.core.correction.Correction` names no flag, since the app's editor shows its
messages too; these only turn the words into one, naming the option a bad word came with.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from ..core.correction import Correction, CorrectionError, low_level, without_prefix
from ..core.errors import ProfileError, brief
from ..core.profile import Range, check_range

_NUMBER = r"([+-]?[0-9]{1,4000})"  # more digits than Python converts is no FAP value either
_RANGE = re.compile(rf"^\s*([A-Za-z_0-9]+)\s*=\s*{_NUMBER}\s*[:,]\s*{_NUMBER}\s*$", re.ASCII)
_VALUE = re.compile(rf"^\s*([A-Za-z_0-9]+)\s*=\s*{_NUMBER}\s*$", re.ASCII)


def _words(texts: Iterable[str], pattern: re.Pattern[str], option: str, usage: str,
           twice: str) -> dict[int, tuple[str, re.Match[str]]]:
    """FAP -> (text, match) for each of an option's words, each FAP at most once (``twice``
    says how a second one is called)."""
    out: dict[int, tuple[str, re.Match[str]]] = {}
    for text in texts:
        m = pattern.match(text)
        if not m:
            raise CorrectionError(f"{option} {brief(text)}: write {usage}")
        num = low_level(m[1], f"{option} {text}")
        if num in out:
            raise CorrectionError(f"{option}: FAP {num} is {twice}")
        out[num] = (text, m)
    return out


def parse_correction(reason: str, sets: Iterable[str] = (), values: Iterable[str] = (),
                     drops: Iterable[str] = ()) -> Correction:
    """A correction from the command line's words: ``FAP=LO:HI``, ``FAP=V`` and ``FAP``, where FAP
    is a number or a name (``open_jaw=100:300``)."""
    ranges: dict[int, Range] = {}
    for num, (text, m) in _words(sets, _RANGE, "--set", "FAP=LO:HI, e.g. 3=100:300 or "
                                 "open_jaw=100:300", "set twice").items():
        try:
            ranges[num] = check_range("the correction", num, (int(m[2]), int(m[3])))[1]
        except ProfileError as err:
            raise CorrectionError(f"--set {text}: {without_prefix(err)}") from None
    edits = {num: int(m[2]) for num, (_, m) in
             _words(values, _VALUE, "--value", "FAP=V, e.g. 3=250", "given twice").items()}
    dropped = [low_level(t.strip(), f"--drop {t}") for t in drops]
    return Correction(reason, ranges, frozenset(dropped), edits)
