"""Make a blind-judging set of renders (issue #19's check of the shading):

    .venv/bin/python tools/make_blind_set.py --out DIR --key KEY.json [--seed N]

Every archetype profile of the packaged library at the centres of its ranges, and the neutral face,
each rendered twice (front view, 512 px): with the wrinkle shading and without it (``--no-wrinkles``,
``RenderRequest(wrinkles=False)``). The images get neutral names (``img_01.png`` ...) in an order
shuffled by the seed, and are written in name order (so neither the names nor the files' times say
which two show the same profile); what each one shows goes to the key, which must lie outside DIR
so the judge is never handed it. The judge, who has not seen the code, picks one of the seven
categories for each image; ``docs/renders/README.md`` ("Blind check") holds the result.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
from pathlib import Path

from PIL import Image

from fapreview.core.library import load_library
from fapreview.core.profile import centre, round_half_away
from fapreview.face.render import RenderRequest, RenderService

SIZE = 512
VIEW = "front"
CATEGORIES = ("joy", "sadness", "anger", "fear", "disgust", "surprise", "neutral")


def faces() -> list[tuple[str, str, dict[int, int]]]:
    """(name, category, FAP values) of each face shown: the library's profiles at their ranges'
    centres, then neutral."""
    shown = [(p.name, p.archetype or p.name.split("-")[0],
              {f: round_half_away(centre(r)) for f, r in p.faps.items()})
             for p in load_library().all_profiles()]
    return [*shown, ("neutral", "neutral", {})]


def plan(seed: int) -> list[tuple[str, str, str, dict[int, int], bool]]:
    """(file name, profile, category, values, wrinkles) of every image, names in shuffled order."""
    items = [(name, category, values, wrinkles) for name, category, values in faces()
             for wrinkles in (True, False)]
    random.Random(seed).shuffle(items)
    width = len(str(len(items)))
    return [(f"img_{k:0{width}d}.png", *item) for k, item in enumerate(items, start=1)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True, help="the folder of images for the judge")
    ap.add_argument("--key", type=Path, required=True, help="the key (JSON), outside --out")
    ap.add_argument("--seed", type=int, default=19, help="the shuffle's seed (default 19)")
    args = ap.parse_args(argv)
    out, key = args.out.resolve(), args.key.resolve()
    if out in key.parents:
        print(f"error: the key {key} must not lie inside {out}: the judge would see it", file=sys.stderr)
        return 2
    if out.exists() and any(out.iterdir()):
        print(f"error: {out} is not empty: a judge must see only this set", file=sys.stderr)
        return 2
    images = plan(args.seed)
    with RenderService() as svc:
        pictures = {name: svc.render(RenderRequest.of(values, size=SIZE, view=VIEW, wrinkles=wrinkles)).image
                    for name, _, _, values, wrinkles in images}
    out.mkdir(parents=True, exist_ok=True)
    for name, *_ in images:  # in name order: the files' times follow the shuffled names
        Image.fromarray(pictures[name]).save(out / name)
    record = {
        "about": "what each image of the blind set shows (tools/make_blind_set.py); never give it to the judge",
        "seed": args.seed, "size": SIZE, "view": VIEW, "categories": list(CATEGORIES),
        "images": {name: {"profile": profile, "category": category, "wrinkles": wrinkles,
                          "values": {str(f): v for f, v in sorted(values.items())}}
                   for name, profile, category, values, wrinkles in images},
    }
    key.parent.mkdir(parents=True, exist_ok=True)
    key.write_text(json.dumps(record, indent=1) + "\n")
    print(f"wrote {len(images)} images to {out} and the key to {key}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
