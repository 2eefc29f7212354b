"""``make bench``: every benchmark script in tools/, one after the other.

Each script measures its figures side by side with a baseline in the same run and prints ratios,
because these machines are shared and noisy; none of them is a timed test.
"""

from __future__ import annotations

import importlib
import sys

SCRIPTS = ("tools.bench_face", "tools.bench_store", "tools.bench_study", "tools.bench_app",
           "tools.bench_app_store")


def main() -> int:
    status = 0
    for name in SCRIPTS:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as err:
            print(f"== {name}: not available ({err})")
            continue
        print(f"== {name}", flush=True)
        status |= int(module.main() or 0)
    return status


if __name__ == "__main__":
    sys.exit(main())
