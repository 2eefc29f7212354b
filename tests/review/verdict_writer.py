"""A separate process that records verdicts through the store, printing each one after the store
returned (that is, after COMMIT). Used by test_concurrency.py; not a test itself.

usage: verdict_writer.py DB REVIEWER COUNT CANDIDATES [START_FILE]
"""

from __future__ import annotations

import os
import sys
import time

from fapreview.core.review_terms import Verdict
from fapreview.review.store import Store


def main() -> int:
    db, reviewer, count, candidates = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    start = sys.argv[5] if len(sys.argv) > 5 else None
    verdicts: tuple[Verdict, ...] = ("approve", "reject", "skip")
    with Store.open(db) as store:
        print("ready", flush=True)
        while start and not os.path.exists(start):  # both writers begin at the same moment
            time.sleep(0.001)
        for i in range(count):
            target = f"{i % candidates + 1}" if i % 3 else f"{i % candidates + 1}/{i % 2 + 1}"
            row = store.record_verdict(reviewer, target, verdicts[i % 3], comment=f"{reviewer} #{i}")
            print(f"stored {row.id} {row.target} {row.verdict} {i}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
