"""A panel of reviewer processes judging at once: forks one child per reviewer URL (after the
imports, so that twenty processes start in milliseconds), each opening its own store as its own
role and recording COUNT verdicts once all are connected. Prints one line per child: ``done NAME
STORED`` or ``error NAME MESSAGE``. Used by test_panel.py; not a test itself.

usage: panel_writer.py COUNT CANDIDATES URL...
"""

from __future__ import annotations

import os
import sys

from fapreview.core.review_terms import Verdict
from fapreview.review.errors import StoreError
from fapreview.review.store import Store

VERDICTS: tuple[Verdict, ...] = ("approve", "reject", "skip")


def judge(url: str, count: int, candidates: int, go: int) -> int:
    name = ""
    try:
        with Store.open(url) as store:
            name = store.role or "?"
            os.read(go, 1)  # everyone connected: begin together
            for i in range(count):
                target = f"{i % candidates + 1}" if i % 3 else f"{i % candidates + 1}/{i % 2 + 1}"
                store.record_verdict(name, target, VERDICTS[i % 3], comment=f"{name} #{i}")
        say(f"done {name} {count}")
        return 0
    except StoreError as err:
        say(f"error {name} {err}")
        return 1


def say(line: str) -> None:
    os.write(1, (line + "\n").encode())  # one write: the children's lines never interleave


def main() -> int:
    count, candidates, urls = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3:]
    go_read, go_write = os.pipe()
    children = []
    for url in urls:
        pid = os.fork()
        if pid == 0:
            os.close(go_write)
            os._exit(judge(url, count, candidates, go_read))
        children.append(pid)
    os.close(go_read)
    os.write(go_write, b"g" * len(urls))
    status = 0
    for pid in children:
        _, code = os.waitpid(pid, 0)
        status |= int(code != 0)
    return status


if __name__ == "__main__":
    sys.exit(main())
