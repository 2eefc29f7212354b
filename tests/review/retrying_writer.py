"""A reviewer's loop of verdicts that outlives its server: each verdict gets its UUID once and is
sent again with it after a StoreError, until stored; prints ``stored ID TARGET VERDICT I`` after
each acknowledged verdict and ``error I MESSAGE`` for each failed attempt. Used by
test_panel.py; not a test itself.

usage: retrying_writer.py DB REVIEWER COUNT CANDIDATES
"""

from __future__ import annotations

import sys
import time
import uuid

from fapreview.core.review_terms import Verdict
from fapreview.review.errors import StoreError
from fapreview.review.store import Store


def main() -> int:
    db, reviewer, count, candidates = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    verdicts: tuple[Verdict, ...] = ("approve", "reject", "skip")
    with Store.open(db) as store:
        print("ready", flush=True)
        for i in range(count):
            target = f"{i % candidates + 1}" if i % 3 else f"{i % candidates + 1}/{i % 2 + 1}"
            made = uuid.uuid4()  # once per verdict, whatever happens to the server
            while True:
                try:
                    row = store.record_verdict(reviewer, target, verdicts[i % 3],
                                               comment=f"{reviewer} #{i}", uuid=made)
                    break
                except StoreError as err:
                    print(f"error {i} {err}", flush=True)
                    time.sleep(0.05)
            print(f"stored {row.id} {row.target} {row.verdict} {i}", flush=True)
            time.sleep(0.002)  # a reviewer's pace, so that the loop spans the restart
    return 0


if __name__ == "__main__":
    sys.exit(main())
