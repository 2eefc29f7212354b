"""Benchmark of ``fapreview rules fit`` (not a timed test): a review of 1,000 approved profiles,
fitted end to end (read from the store, solved, reported, with the leave-one-request-out error),
against a baseline measured side by side in the same run: generating the same 1,000 candidates
once with the rules, which any request does. These machines are shared and noisy, so the ratio
says more than the seconds. Target: the fit under 10 s.

The review is an SQLite file: the candidates of 250 requests (points all round the wheel, none a
word of an archetype's own category, so the same-category power stays unconstrained), each
corrected to what a hidden rule set makes and approved, as a panel would.

Run: ``.venv/bin/python -m tools.bench_rules`` (``--quick``: 200 profiles).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from fapreview.core.correction import Correction
from fapreview.core.generate import Options, Request, Result, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.core.ruleset import Params, RuleSet
from fapreview.review.rule_fit import collect, fit_store
from fapreview.review.store import Store

TARGET_S = 10.0
HIDDEN = RuleSet("hidden", Params(weight_start=0.15, weight_end=0.7, activation_shift=6.0,
                                  length_factor=0.6, rule4_factor=0.35, category_power=1.6))


def _points(n: int, seed: int = 3) -> list[tuple[float, float]]:
    """``n`` points round the wheel, away from the origin (each has an adjacent pair)."""
    rng = np.random.default_rng(seed)
    angles, radii = rng.uniform(0, 2 * np.pi, n), rng.uniform(1.0, 3.0, n)
    return [(round(float(r * np.sin(a)), 3), round(float(r * np.cos(a)), 3))
            for a, r in zip(angles, radii, strict=True)]


def _requests(profiles: int) -> list[Request]:
    out: list[Request] = []
    i = 0
    lexicon, library = load_lexicon(), load_library()
    points = _points(profiles)
    made = 0
    while made < profiles:
        a, e = points[i]
        i += 1
        out.append(Request(None, a, e, options=Options(samples=0)))
        made += len(generate(out[-1], lexicon, library).candidates)
    return out


def build(path: Path, requests: list[Request], profiles: int) -> int:
    """The review: every candidate corrected to the hidden rules' ranges and approved."""
    lexicon, library = load_lexicon(), load_library()
    made = 0
    with Store.open(path) as store:
        for req in requests:
            ours = generate(req, lexicon, library)
            theirs = generate(Request(None, req.activation, req.evaluation,
                                      options=Options(samples=0, rules=HIDDEN)), lexicon, library)
            request_id = store.add_result(ours, "lead")
            for row, c, h in zip(store.candidates(request_id=request_id), ours.candidates,
                                 theirs.candidates, strict=True):
                if made == profiles or dict(c.faps) == dict(h.faps):
                    continue
                correction = Correction("the panel's rules", ranges=dict(h.faps),
                                        drop=frozenset(set(c.faps) - set(h.faps)))
                revised = store.add_revision("lead", row.id, correction, samples=0, seed=1)
                store.record_verdict("lead", revised.id, "approve")
                made += 1
    return made


def _seconds(fn: object) -> float:
    start = time.perf_counter()
    fn()  # type: ignore[operator]
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="200 profiles instead of 1,000")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each (3)")
    parser.add_argument("--review", metavar="FILE",
                        help="keep the review in FILE, and use it again when it is there")
    args = parser.parse_args(argv)
    profiles = 200 if args.quick else 1000
    requests = _requests(profiles)
    lexicon, library = load_lexicon(), load_library()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(args.review) if args.review else Path(tmp) / "panel.sqlite3"
        made = profiles if path.exists() else build(path, requests, profiles)
        results: list[Result] = []
        fit_times, base_times, read_times = [], [], []
        with Store.open(path, readonly=True) as store:
            for _ in range(args.repeat):  # interleaved: both see the same neighbours
                base_times.append(_seconds(lambda: results.extend(
                    generate(r, lexicon, library) for r in requests)))
                read_times.append(_seconds(lambda: collect(store)))
                fit_times.append(_seconds(lambda: fit_store(store, "bench")))
            fit, found = fit_store(store, "bench")
    fit_s, base_s = statistics.median(fit_times), statistics.median(base_times)
    print(f"rules fit of {len(found.examples)} approved profiles ({made} made) of "
          f"{len(requests)} requests: median {fit_s:.2f} s (reading the review "
          f"{statistics.median(read_times):.2f} s), target under {TARGET_S:.0f} s: "
          f"{'met' if fit_s < TARGET_S else 'MISSED'}")
    print(f"baseline, generating the {sum(len(r.candidates) for r in results) // args.repeat} "
          f"candidates of those requests once: median {base_s:.2f} s; ratio {fit_s / base_s:.1f}")
    print("fitted: " + ", ".join(
        f"{e.name} {e.value:.4g} (hidden {getattr(HIDDEN.params, e.name):.4g}"
        + ("" if e.constrained else f"; {e.status}: {e.why}") + ")" for e in fit.estimates))
    return 0 if fit_s < TARGET_S else 1


if __name__ == "__main__":
    sys.exit(main())
