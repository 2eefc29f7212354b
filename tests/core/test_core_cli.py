"""The command line over the core: one run as a user runs it (a real ``python -m fapreview``
process, its exit status and output), the rest in this process (``cli_run``), which tests the same
command without paying a fresh interpreter each time."""

import json
import subprocess
import sys

import pytest

from cli_run import run_main
from fapreview.core.fapfile import read_fap


def run(*args, check=True):
    proc = run_main(args)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_generate_table():
    proc = subprocess.run([sys.executable, "-m", "fapreview", "generate", "depressed", "--samples", "2"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    out = proc.stdout
    assert "fear (145.0 deg) + sadness (229.6 deg)" in out
    assert "candidate fear0+sadness0" in out
    assert "open_jaw" in out and "rule 4" in out and "[137, 192]" in out


def test_generate_json_shape(tmp_path):
    data = json.loads(run("generate", "--ae", "-0.3,-2.5", "--pair", "fear,sadness",
                          "--samples", "3", "--seed", "7", "--json").stdout)
    assert set(data) >= {"request", "candidates"}
    assert data["request"]["options"]["seed"] == 7
    c = data["candidates"][0]
    assert set(c) >= {"id", "pair", "profiles", "faps", "trace", "samples"}
    assert c["pair"] == ["fear", "sadness"] and c["profiles"] == [0, 0]
    assert c["faps"]["3"] == [137, 192]
    assert c["trace"]["3"]["rule"] == "rule 4"
    assert len(c["samples"]) == 3 and set(c["samples"][0]["values"]) == set(c["faps"])


def test_generate_writes_json_and_one_fap_per_sample(tmp_path):
    run("generate", "suspicious", "--samples", "2", "-o", str(tmp_path))
    data = json.loads((tmp_path / "suspicious.json").read_text())
    faps = sorted(tmp_path.glob("*.fap"))
    assert len(faps) == 2 * len(data["candidates"])
    first = data["candidates"][0]
    seq = read_fap(tmp_path / f"suspicious_{first['id']}_sample1.fap")
    assert {str(k): v for k, v in seq.frames[0].values.items()} == first["samples"][0]["values"]


def test_generate_writes_animated_files(tmp_path):
    run("generate", "worried", "--samples", "1", "--animated", "--fps", "10", "--onset", "0.3",
        "--apex", "0.2", "--offset", "0.4", "-o", str(tmp_path))
    data = json.loads((tmp_path / "worried.json").read_text())
    first = data["candidates"][0]
    seq = read_fap(tmp_path / f"worried_{first['id']}_sample1.fap")
    assert seq.fps == 10 and len(seq.frames) == 3 + 2 + 4
    apex = {str(k): v for k, v in seq.frames[3].values.items()}
    assert apex == first["samples"][0]["values"]
    assert all(v == 0 for v in seq.frames[0].values.values())


def test_same_seed_same_output():
    a = run("generate", "guilty", "--seed", "3", "--json").stdout
    assert a == run("generate", "guilty", "--seed", "3", "--json").stdout
    assert a != run("generate", "guilty", "--seed", "4", "--json").stdout


@pytest.mark.parametrize("args, message", [
    (["generate", "depresed"], "did you mean depressed"),
    (["generate", "--ae", "1,x"], "numbers"),
    (["generate", "--ae", "nan,1"], "finite"),
    (["generate", "depressed", "--ae", "1,1"], "either a word"),
    (["generate", "delighted", "--pair", "fear,sadness"], "not on the arc"),
    (["generate", "depressed", "--pair", "fear,unicorn"], "no profile of 'unicorn'"),
    (["generate", "depressed", "--seed", "-1"], "seed"),
    (["generate", "depressed", "--library", "/nonexistent.json"], "cannot read"),
    (["fap", "validate", "/nonexistent.fap"], "cannot read"),
])
def test_bad_input_gets_one_line_and_no_traceback(args, message):
    proc = run(*args, check=False)
    assert proc.returncode == 2
    assert message in proc.stderr
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_fap_validate(tmp_path):
    run("generate", "depressed", "--samples", "1", "-o", str(tmp_path))
    out = run("fap", "validate", str(tmp_path / "depressed_fear0+sadness0_sample1.fap")).stdout
    assert "valid .fap" in out and "open_jaw" in out
    bad = tmp_path / "bad.fap"
    bad.write_text("2.1 x 25 1\n0 0 1\n0 5\n")
    proc = run("fap", "validate", str(bad), check=False)
    assert proc.returncode == 2 and f"{bad}:2" in proc.stderr and "68 flags" in proc.stderr


def test_lexicon_and_archetypes_listings():
    lex = run("lexicon").stdout
    assert "PROVISIONAL" in lex and "guilty" in lex
    assert sum("PROVISIONAL" in line for line in lex.splitlines()) == 2
    arch = run("archetypes").stdout
    assert "fear-0" in arch and "published" in arch and "authored" in arch


def test_reproduce_table2():
    out = run("reproduce", "table2").stdout
    assert "default:" in out and "literal:" in out and "Table 2" in out


def test_generate_draws_a_pair_once_unless_told_otherwise():
    # depressed's candidates ask the inner brows 31/32 alike: drawn alike by default
    paired = json.loads(run("generate", "depressed", "--samples", "6", "--json").stdout)
    assert paired["request"]["options"]["pair_draws"] == "paired"
    alike = [(s["values"]["31"], s["values"]["32"]) for c in paired["candidates"]
             for s in c["samples"] if c["faps"]["31"] == c["faps"]["32"]]
    assert alike and all(a == b for a, b in alike)
    alone = json.loads(run("generate", "depressed", "--samples", "6", "--json",
                           "--pair-draws", "independent").stdout)
    assert "pair_draws" not in alone["request"]["options"]  # what its absence means
    assert any(s["values"]["31"] != s["values"]["32"] for c in alone["candidates"]
               for s in c["samples"])
