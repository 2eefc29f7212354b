"""Fuzzing the core's readers: the `.fap` reader, the library and lexicon loaders and the candidates
file reader. Random bytes, and mutations of valid files (a value swapped for an odd one, a key
dropped or added, a line deleted, repeated or cut), must give the file's contents or a
:class:`FapreviewError`, never another exception."""

from __future__ import annotations

import copy
import json
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from fapreview.core import jsonio
from fapreview.core.datafile import dumps
from fapreview.core.errors import FapreviewError
from fapreview.core.fapfile import format_sequence, format_static, read_fap
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library, parse_library
from fapreview.core.values import BOUNDS

FAST = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
MANY = settings(FAST, max_examples=400)
WORK = Path(tempfile.mkdtemp(prefix="fapreview-fuzz-"))


def profile(archetype: str, index: int, faps: dict) -> dict:
    return {"id": f"{archetype}-{index}", "archetype": archetype, "index": index, "faps": faps,
            "provenance": {"source": "a lab", "kind": "authored", "action_units": {"AU1": 0.5}}}


# Small files, so that most mutations land on a FAP, a bound, a word or a number.
LIBRARY = {"format": "fapreview-library", "version": 1, "profiles": [
    profile("fear", 0, {"3": [400, 560], "31": [-50, 120]}),
    profile("sadness", 0, {"31": [100, 200], "48": [-2000, 0]}),
    profile("sadness", 1, {"19": [-310, -110]})]}
LEXICON = {"format": "fapreview-lexicon", "version": 1, "entries": [
    {"term": "bored", "activation": -1.5, "evaluation": -0.8, "source": "a lab"},
    {"term": "scared", "activation": 1.0, "evaluation": -2.0, "source": "a lab", "anchor_of": "fear"},
    {"term": "worried", "remove": True},
    {"term": "glum", "activation": -1.0, "evaluation": -1.5, "source": "s", "pair": ["fear", "sadness"],
     "provisional": True, "reason": "a guess"}]}
RESULT = jsonio.result_to_dict(generate(Request(term="depressed", options=Options(samples=1)),
                                        load_lexicon(), parse_library(json.dumps(LIBRARY), "lib")))
FAPS = [format_static("x", {3: 100, 31: -50, 48: 2000}),
        format_sequence("y", {3: 300, 19: -100}, fps=4, onset=0.5, apex=0.25, offset=0.5),
        "# by hand\r\n2.1 hl 25 1\r\n" + " ".join(["1", "1", "1"] + ["0"] * 65)
        + "\r\n0 1 2 32 0 1 40 0 0 1 0 300\r\n"]

ODD_TOKENS = ["nan", "inf", "-0", "1e5", "1e300", "29.97", "2147483648", "9" * 30, "9" * 5000, "", "#",
              "\u0661", "\u00b2", "2.1",
              "+", "-", "0x10", "1_0", "\r", "\t", "\x00", "\u00e9", "68", "69", "1", "0"]
KEYS = ["3", "03", "F3", " 3", "\u00b2", "\u0663", "1", "2", "69", "-1", "", "open_jaw", "id",
        "term", "faps", "source", "anchor_of", "pair", "remove", "samples", "seed", "values",
        "trace", "raw", "inputs", "options", "activation", "r1", "notes", "index", "archetype"]
ATOMS = (st.none() | st.booleans() | st.integers(-3, 3) | st.integers(-10**25, 10**25)
         | st.integers(-10**400, 10**400) | st.floats(allow_nan=True, allow_infinity=True)
         | st.sampled_from([0.5, -0.0, 3.5, 3.51, 8640, 8641, 314160, 2**31, 2**63, 1e-300, 1e308])
         | st.text(max_size=6) | st.sampled_from(KEYS + ["fear", "joy", "sadness", "x" * 200]))
JSON_VALUES = st.recursive(
    ATOMS, lambda inner: st.lists(inner, max_size=3)
    | st.dictionaries(st.sampled_from(KEYS) | st.text(max_size=3), inner, max_size=3),
    max_leaves=6)


def write(data: bytes) -> Path:
    path = WORK / "fuzzed"
    path.write_bytes(data)
    return path


def must_not_crash(load, data: bytes):
    """``load`` of a file holding ``data``: its result, or None when it refused the file."""
    try:
        return load(write(data))
    except FapreviewError as err:
        assert "\n" not in str(err), str(err)  # one line, whatever the input held
        return None


# ----------------------------------------------------------------------------- .fap
@st.composite
def mutated_lines(draw, text: str) -> bytes:
    lines = text.split("\n")
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["token", "delete", "repeat", "insert", "cut", "swap"]))
        if op == "token" and lines[i].split():
            tokens = lines[i].split(" ")
            tokens[draw(st.integers(0, len(tokens) - 1))] = draw(st.sampled_from(ODD_TOKENS))
            lines[i] = " ".join(tokens)
        elif op == "delete" and len(lines) > 1:
            del lines[i]
        elif op == "repeat":
            lines.insert(i, lines[i])
        elif op == "insert":
            lines.insert(i, draw(st.sampled_from(ODD_TOKENS + ["   ", "# c"])))
        elif op == "cut":
            lines[i] = lines[i][: draw(st.integers(0, len(lines[i])))]
        elif op == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
    return "\n".join(lines).encode("utf-8", "surrogatepass")


def check_fap(data: bytes) -> None:
    seq = must_not_crash(read_fap, data)
    if seq is not None:
        assert 1 <= seq.fps <= 1000 and seq.frames
        for frame in seq.frames:
            assert all(abs(v) <= BOUNDS[f] for f, v in frame.values.items())


@FAST
@given(st.binary(max_size=400))
def test_fap_reader_random_bytes(data):
    check_fap(data)


def _fap_with(token: str) -> bytes:
    return FAPS[0].replace(" 100 ", f" {token} ", 1).encode()


@MANY
@given(st.sampled_from(FAPS).flatmap(mutated_lines))
@example(_fap_with("9" * 5000))  # each a crash or a value that got in, found by this test
@example(_fap_with("2147483648"))
@example(FAPS[0].replace(" 25 ", " 1e300 ", 1).encode())
def test_fap_reader_mutated_files(data):
    check_fap(data)


# ----------------------------------------------------------------------------- JSON files
def paths(tree, prefix=()):
    """Every place in a JSON tree, as the keys that lead there (deepest first, since the
    strategies draw the first ones most: the leaves are where the numbers and words are)."""
    return sorted(_paths(tree, prefix), key=len, reverse=True)


def _paths(tree, prefix):
    out = [prefix]
    if isinstance(tree, dict):
        for k, v in tree.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            out += _paths(v, (*prefix, i))
    return out


@st.composite
def mutated_json(draw, tree) -> bytes:
    tree = copy.deepcopy(tree)
    for _ in range(draw(st.integers(1, 3))):
        where = draw(st.sampled_from(paths(tree)))
        if not where:
            continue
        parent = tree
        for key in where[:-1]:
            parent = parent[key]
        op = draw(st.sampled_from(["replace", "replace", "delete", "add", "rename"]))
        if op == "replace":
            parent[where[-1]] = draw(ATOMS | JSON_VALUES)
        elif op == "delete":
            del parent[where[-1]]
        elif op == "rename" and isinstance(parent, dict):
            parent[draw(st.sampled_from(KEYS))] = parent.pop(where[-1])
        elif isinstance(parent, dict):
            parent[draw(st.sampled_from(KEYS) | st.text(max_size=6))] = draw(JSON_VALUES)
        elif isinstance(parent, list):
            parent.insert(where[-1], draw(JSON_VALUES))
    text = json.dumps(tree, allow_nan=True)
    if draw(st.integers(0, 4)) == 0:  # and sometimes a textual cut or splice
        i = draw(st.integers(0, len(text)))
        text = text[:i] + draw(st.sampled_from(["", "[", "{", '"', ",", "}", "]]", "1e999", "\\u"]))\
            + text[i + draw(st.integers(0, 3)):]
    return text.encode("utf-8", "surrogatepass")


def use_library(lib) -> None:
    assert lib.digest and dumps(lib.to_dict())


def use_lexicon(lx) -> None:
    assert lx.digest and all(lx.lookup(t) for t in lx)


def use_result(result) -> None:
    assert dumps(jsonio.result_to_dict(result))


LOADERS: list[tuple[Callable[[Path], Any], Any, Callable[[Any], None]]] = [
    (load_library, LIBRARY, use_library), (load_lexicon, LEXICON, use_lexicon),
           (jsonio.read_result, RESULT, use_result)]


def test_the_files_mutated_are_valid():
    for load, tree, use in LOADERS:
        use(load(write(json.dumps(tree).encode())))
    for text in FAPS:
        check_fap(text.encode())
        assert read_fap(write(text.encode())).frames


@FAST
@given(st.sampled_from(LOADERS), st.binary(max_size=300))
def test_json_readers_random_bytes(loader, data):
    load, _, use = loader
    loaded = must_not_crash(load, data)
    if loaded is not None:
        use(loaded)


def _json_with(loader: int, old: str, new: str) -> tuple:
    text = json.dumps(LOADERS[loader][1])
    assert old in text
    return LOADERS[loader], text.replace(old, new, 1).encode()


@MANY
@given(st.sampled_from(LOADERS).flatmap(lambda lo: st.tuples(st.just(lo), mutated_json(lo[1]))))
@example(_json_with(0, '"31": [-50', '"\u00b2": [-50'))  # each a crash found by this test
@example(_json_with(0, '[400, 560]', '{"0": 1, "1": 2}'))
@example(_json_with(1, '"activation": -1.5', '"activation": 1' + "0" * 400))
@example(_json_with(2, '"r1": ', '"r1": 1' + "0" * 400 + ', "x": '))
def test_json_readers_mutated_files(case):
    (load, _, use), data = case
    loaded = must_not_crash(load, data)
    if loaded is not None:
        use(loaded)
