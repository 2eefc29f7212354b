"""How ``dump.sql`` and ``expected.json`` were made: a schema-3 database written from real core
results by the code on ``PYTHONPATH`` (commit 884fe33, before the store took typed objects),
dumped as SQL, and what list, show, history, the results and both exports gave for it then.

    git archive 884fe33 | tar -x -C /tmp/old
    PYTHONPATH=/tmp/old python tests/review/data/schema3/make_fixture.py tests/review/data/schema3

Not a test; ``test_stored_data.py`` reads what it wrote. Since schema 4 (verdict UUIDs) the two
``profiles.json`` hashes are those of the same export with ``"schema": 4``, the one line an export
read through a migrated file changes (checked: putting back 3 gives the hashes made then). Since
schema 5 (revisions) they are those of ``"schema": 5``, and ``summary.csv`` has a last column
``revision_of``, empty on every row of this review (checked: putting back 4 and dropping that
column gives the hashes before).
Since the export names its files by what they hold (``depressed_fear0+sadness0_sample1.fap``, not
``depressed_c1_s0.fap``), counts samples from 1 in ``summary.csv``, adds its ``comments`` column and
records the player target in ``profiles.json``, both exports' hashes are those of the same
database exported by that code (checked: every ``.fap`` body is byte-identical to the one made
then, paired by content; only the header's name token differs). With both changes, the hashes are
those of ``"schema": 5`` and of ``summary.csv`` with ``revision_of`` (empty) before ``comments``
(checked: putting back 4 and dropping that column gives the hashes of the file names' change).
Since schema 6 (studies) the ``profiles.json`` hashes are those of ``"schema": 6`` (checked:
putting back 5 gives the hashes before). Since schema 8 (rule sets) they are those with each
profile's provenance naming the rule set that made it (``"rules": {"name": "default", ...}``,
``"literal"`` for request 2) (checked: dropping ``rules`` gives the hashes before).
From schema 7 on, ``test_stored_data.py`` puts ``"schema": 6`` back into ``profiles.json`` before
hashing it (the one line each new schema changes), so that a migration leaves these hashes alone.
Since targets are written in people's numbering (``12/1`` is candidate 12's first sample, as in the
app and ``summary.csv``), the listings' sample targets are the recorded ones plus 1: in ``history``,
``show`` and ``show policy``, the target column of each verdict line and each ``sample N/M:``
line, and ``show``'s sample columns (``s1 s2``, were ``s0 s1``), changed by a script that adds 1 to
those numbers alone (checked: a line-by-line diff of the old and new file shows only those; seeds,
statuses, tallies and the ``list`` outputs are unchanged, and so are both exports' hashes, which
keep the store's form ``1/0`` in ``profiles.json``). The acts below are the old code's, run by it:
their ``"1/1"``, ``"2/0"`` ... are sample indexes, which today's command line writes ``1/2``,
``2/1`` ...
"""
import contextlib, io, json, sqlite3, sys, tempfile
from pathlib import Path

from fapreview.cli.main import main
from fapreview.core.generate import Options, Request, generate
from fapreview.core.jsonio import dumps, result_to_dict
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.review.store import Store

out_dir = Path(sys.argv[1])
out_dir.mkdir(parents=True, exist_ok=True)
tmp = Path(tempfile.mkdtemp())
db = tmp / "old.sqlite3"
lex, lib = load_lexicon(), load_library()
requests = [
    Request("depressed", options=Options(samples=2, seed=3)),
    Request(None, 0.4, -2.1, pair=("anger", "disgust"), options=Options.literal(samples=1)),
    Request("worried", options=Options(samples=1)),
    Request(None, 2.0, 2.0, pair=("fear", "sadness"), options=Options(samples=0, clamp=True)),
]
with Store.open(db) as s:
    for req in requests:
        s.add_result(generate(req, lex, lib), "anna" if req.term else "bob")
    n = len(s.candidates())
    print("candidates", n)
    acts = [("anna", "1", "approve", "convincing", 8.5), ("bob", "1", "approve", None, None),
            ("carl", "1", "reject", "too strong", 3.0), ("anna", "1/1", "reject", None, None),
            ("anna", "2/0", "approve", None, None), ("bob", "2/1", "reject", None, None),
            ("anna", "3", "reject", None, None), ("anna", "3", "approve", "changed my mind", None),
            ("bob", "5", "approve", None, None), ("anna", "6", "skip", None, None),
            ("bob", "7/0", "approve", None, None), ("anna", "8/0", "approve", None, None),
            ("anna", "9", "approve", None, None), ("carl", "9", "reject", None, None),
            ("bob", "12", "approve", None, None),
            ("anna", f"{n}", "approve", None, None), ("anna", "10/0", "reject", None, None)]
    for who, target, verdict, comment, seconds in acts:
        s.record_verdict(who, target, verdict, comment, seconds)
    s.undo("carl")
    s.cache_render("1/0", "front", (64, 64), "head:0123", b"\x89PNG\r\n\x1a\n" + bytes(range(16)))

def dump(path):
    conn = sqlite3.connect(path)
    text = "\n".join(conn.iterdump()) + "\n"
    meta = {k: conn.execute(f"PRAGMA {k}").fetchone()[0] for k in ("application_id", "user_version")}
    conn.close()
    return text, meta

text, meta = dump(db)
(out_dir / "dump.sql").write_text(text)
print(meta, len(text))

def sha(text):
    import hashlib
    return hashlib.sha256(text.encode()).hexdigest()


def outputs(dbpath):
    res = {}
    def run(*argv):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            code = main([*argv, "--db", str(dbpath)])
        return f"exit {code}\n" + buf.getvalue()
    res["list"] = run("review", "list")
    res["list unanimous"] = run("review", "list", "--policy", "unanimous")
    res["list todo anna"] = run("review", "list", "--todo", "--reviewer", "anna")
    res["list approved"] = run("review", "list", "--status", "approved")
    res["history"] = run("review", "history")
    with Store.open(dbpath, readonly=True) as s:
        ids = [r.id for r in s.candidates()]
        rids = sorted({r.request_id for r in s.candidates()})
        res["result sha256"] = {str(r): sha(dumps(result_to_dict(s.result(r)))) for r in rids}
    res["show"] = {str(i): run("review", "show", str(i)) for i in ids}
    res["show policy"] = run("review", "show", "1", "--policy", "at-least-2")
    ex = {}
    for animated in (False, True):
        folder = Path(tempfile.mkdtemp()) / "out"
        argv = ["export", "-o", str(folder)] + (["--animated"] if animated else [])
        line = run(*argv).replace(str(folder), "OUT")
        ex["animated" if animated else "static"] = {"stdout": line, "files sha256": {
            p.name: sha(p.read_text()) for p in sorted(folder.iterdir())}}
    res["export"] = ex
    return res

before = outputs(db)
# the dump restores the same database
restored = Path(tempfile.mkdtemp()) / "restored.sqlite3"
conn = sqlite3.connect(restored)
conn.execute(f"PRAGMA application_id = {meta['application_id']}")
conn.executescript(text)
conn.execute(f"PRAGMA user_version = {meta['user_version']}")
conn.close()
after = outputs(restored)
assert json.dumps(before) == json.dumps(after).replace(str(restored), str(db)), "dump does not restore"
(out_dir / "expected.json").write_text(json.dumps(before, indent=1, sort_keys=True, ensure_ascii=False) + "\n")
print("ok", {k: len(json.dumps(v)) for k, v in before.items()})
