"""Helpers of the store tests: hand-made results, written in the core's JSON shape and read by the
core's own reader (so the store is tested on the typed objects a candidates file gives), and file
hashes. A module of its own (not conftest) with a name unique in
the suite, so that ``from review_helpers import ...`` cannot pick up another folder's conftest."""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path
from typing import Any

from fapreview.core.generate import Result
from fapreview.core.jsonio import result_from_dict

HERE = Path(__file__).resolve().parent
PYTHON = sys.executable


def make_result(term: str = "depressed", candidates: int = 2, samples: int = 2,
                pair: tuple[str, str] = ("fear", "sadness")) -> Result:
    """A small core result (see :func:`result_dict`)."""
    return result_from_dict(result_dict(term, candidates, samples, pair), "make_result")


def result_dict(term: str = "depressed", candidates: int = 2, samples: int = 2,
                pair: tuple[str, str] = ("fear", "sadness")) -> dict[str, Any]:
    """A small result dict in the shape of ``fapreview.core.jsonio.result_to_dict``."""
    return {
        "format": "fapreview-candidates",
        "version": 1,
        "request": {"term": term, "activation": None, "evaluation": None, "pair": list(pair),
                    "options": {"samples": samples, "seed": 7}},
        "context": {"activation": -0.3, "evaluation": -2.5, "mode": "pair"},
        "lexicon_digest": "a" * 64,
        "library_digest": "b" * 64,
        "candidates": [
            {
                "id": f"{pair[0]}{k}+{pair[1]}0",
                "name": f"{term}-m{k}",
                "pair": list(pair),
                "profiles": [k, 0],
                "faps": {"3": [160 + k, 230], "19": [-310, -110 - k]},
                "provenance": {"kind": "generated", "source": "test", "from": [f"{pair[0]}-{k}", f"{pair[1]}-0"]},
                "trace": {"3": {"rule": "rule 4", "result": [160 + k, 230]},
                          "19": {"rule": "rule 2", "result": [-310, -110 - k]}},
                "samples": [{"seed": 1000 * k + i, "values": {"3": 190 + i, "19": -200 - k}}
                            for i in range(samples)],
            }
            for k in range(candidates)
        ],
    }


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def snapshot(folder: Path) -> dict[str, str]:
    """Every file under ``folder`` (hidden ones too) -> its hash."""
    return {str(p.relative_to(folder)): sha256(p) for p in sorted(folder.rglob("*")) if p.is_file()}


def raw_connection(store: Any) -> Any:
    """A plain driver connection to ``store``'s database, behind the store's back (autocommit):
    sqlite3 for a file, psycopg for a server (as the store's own role)."""
    if store.engine == "sqlite":
        import sqlite3
        return sqlite3.connect(store.path, isolation_level=None)
    import psycopg
    return psycopg.connect(store.location, autocommit=True)


def raw_errors() -> tuple[type[BaseException], ...]:
    """What either driver raises for a statement the database refuses."""
    import sqlite3

    import psycopg
    return (sqlite3.DatabaseError, psycopg.Error)
