"""``fapreview rules fit|show|compare``, ``generate --rules`` and ``reproduce table2 --rules`` from
the command line, on both engines; bad input is one line and exit status 2, and loses nothing."""

from __future__ import annotations

import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fapreview.cli.main import main
from fapreview.core.correction import Correction
from fapreview.core.generate import Options, Request, generate
from fapreview.core.reproduce import DEPRESSED
from fapreview.core.ruleset import load_rule_set
from fapreview.review.store import Store


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def table2_review(target: str | Path, lexicon, library) -> list[str]:
    """A review whose panel corrected depressed's fear P(0) + sadness P(0) candidate to Table 2
    and approved worried's first candidate as the rules made it; its --db arguments."""
    with Store.open(target) as store:
        for term in ("depressed", "worried"):
            store.add_result(generate(Request(term, options=Options(samples=1)), lexicon,
                                      library), "anna")
        revised = store.add_revision("anna", 1, Correction("Table 2", ranges=DEPRESSED),
                                     samples=1)
        for who, cid in (("anna", revised.id), ("bob", revised.id), ("anna", 5)):
            store.record_verdict(who, cid, "approve")
    return ["--db", str(target), "--reviewer", "anna"]


def test_fit_writes_a_set_that_generate_and_table2_use(table2_review: list[str], tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    out_file = tmp_path / "fitted.json"
    code, out, err = run(capsys, "rules", "fit", "--name", "panel", "-o", str(out_file),
                         *table2_review)
    assert code == 0, err
    assert out.startswith("rules fit: 2 approved profiles of 2 requests")
    assert "unconstrained" in out and "category_power" in out
    assert "used: candidates 5, 7; revisions #1; verdicts #1, #2, #3" in out
    assert "left out in turn" in out and "error per FAP" in out
    fitted = load_rule_set(str(out_file))
    assert fitted.name == "panel" and fitted.provenance["fit"]["profiles"] == 2
    code, out, _ = run(capsys, "reproduce", "table2", "--rules", str(out_file))
    assert code == 0
    figure = next(line for line in out.splitlines() if line.startswith("the best of the"))
    assert "24 fixed readings" in figure and "74.6 FAP units per bound" in figure
    assert float(figure.rsplit(": ", 1)[1]) < 74.6
    code, out, _ = run(capsys, "generate", "depressed", "--rules", str(out_file), "--json",
                       "--samples", "0")
    data = json.loads(out)
    assert data["request"]["options"]["rules"]["name"] == "panel"
    assert data["candidates"][0]["trace"]["3"]["params"]["rule4_factor"] == \
        fitted.params.rule4_factor


def test_compare_prints_a_table_and_draws_the_residuals(table2_review: list[str], tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    fitted = tmp_path / "fitted.json"
    assert run(capsys, "rules", "fit", "-o", str(fitted), "--no-held-out", *table2_review)[0] == 0
    png = tmp_path / "residuals.png"
    code, out, err = run(capsys, "rules", "compare", "default", str(fitted), "--png", str(png),
                         *table2_review)
    assert code == 0, err
    assert "mean absolute bound difference against 2 approved profiles" in out
    line = next(x for x in out.splitlines() if x.startswith("mean absolute bound difference"))
    found = re.search(r": default ([\d.]+), fitted ([\d.]+) FAP units$", line)
    assert found is not None, line
    default_err, fitted_err = float(found[1]), float(found[2])
    assert fitted_err < default_err
    image = np.asarray(Image.open(io.BytesIO(png.read_bytes())).convert("RGB"))
    colours = {tuple(c) for c in image.reshape(-1, 3)[::7]}
    # matplotlib's first two bar colours, one per set
    assert (31, 119, 180) in colours and (255, 127, 14) in colours


def test_show_names_every_parameter(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "rules", "show", "literal")
    assert code == 0 and out.startswith("rule set literal (sha256")
    for name in ("weight_start", "weight_end", "activation_shift", "length_factor",
                 "rule4_factor", "category_power"):
        assert f"  {name} " in out
    assert "tan^-1(a/e)" in out


@pytest.mark.parametrize(("argv", "said"), [
    (("rules", "show", "nosuch"), "no rule set called 'nosuch'"),
    (("generate", "depressed", "--rules", "literal", "--literal"), "--rules and --literal"),
    (("generate", "depressed", "--rules", "BAD"), "not valid JSON"),
    (("rules", "compare", "default", "BAD"), "not valid JSON"),
    (("reproduce", "table2", "--rules", "BAD"), "not valid JSON"),
])
def test_bad_input_is_one_line(argv: tuple[str, ...], said: str, tmp_path: Path,
                               capsys: pytest.CaptureFixture[str],
                               monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "BAD").write_text("{not json", "utf-8")
    code, out, err = run(capsys, *argv)
    assert code == 2 and said in err and len(err.strip().splitlines()) == 1 and out == ""


def test_fit_replaces_only_a_rule_set_file(table2_review: list[str], tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    precious = tmp_path / "notes.json"
    precious.write_text('{"mine": true}', "utf-8")
    code, _, err = run(capsys, "rules", "fit", "-o", str(precious), *table2_review)
    assert code == 2 and "is not a rule set file" in err
    assert precious.read_text("utf-8") == '{"mine": true}'


def test_fit_keeps_the_set_for_the_request_forms(table2_review: list[str],
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "rules", "fit", "--name", "kept", "--keep", "--no-held-out",
                       *table2_review)
    assert code == 0 and "kept in" in out and "rule set #1 kept" in out
    code, out, _ = run(capsys, "rules", "show", "kept", *table2_review)
    assert code == 0 and out.startswith("rule set kept (sha256")


def test_fit_per_pair_reports_each_pair(table2_review: list[str],
                                        capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "rules", "fit", "--per-pair", *table2_review)
    assert code == 0, err
    assert "pair fear+sadness: " in out and "pair fear: " in out
    assert "left out in turn (each request predicted" in out
