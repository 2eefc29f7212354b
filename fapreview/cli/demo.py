"""``make run`` until the review app exists: the generator on the paper's examples."""

from __future__ import annotations

import sys

from .main import main

EXAMPLES = (["generate", "depressed", "--samples", "2"],
            ["generate", "suspicious", "--samples", "2"],
            ["generate", "guilty", "--samples", "2"],
            ["reproduce", "table2"])


def run() -> int:
    for argv in EXAMPLES:
        print(f"$ fapreview {' '.join(argv)}", flush=True)
        status = main(argv)
        if status:
            return status
        print(flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(run())
