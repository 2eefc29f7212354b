"""Remake the renders of docs/face.md and docs/renders/README.md (``python -m tools.make_renders``).

Each image is what ``fapreview render`` makes for the same values (candidate 0 of a word at the
centres of its ranges is ``--sample 0``), pasted side by side under a label strip; the docs say
which command gives each panel.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from fapreview.core.faps import FAPS
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.core.profile import centre_values
from fapreview.face.render import RenderRequest, RenderService

OUT = Path(__file__).resolve().parents[1] / "docs" / "renders"
WORDS = ("joy", "sadness", "anger", "fear", "disgust", "surprise", "depressed", "suspicious")
LABEL = 22


def centres(word: str, candidate: int = 0) -> dict[int, int]:
    c = generate(Request(word, options=Options(samples=1)), load_lexicon(), load_library()).candidates[candidate]
    return centre_values(c.faps)


def profile(name: str) -> dict[int, int]:
    p = next(p for p in load_library().all_profiles() if p.name == name)
    return centre_values(p.faps)


def strip(images: list[np.ndarray], labels: list[str]) -> Image.Image:
    """Images side by side, each under its label."""
    w, h = images[0].shape[1], images[0].shape[0]
    out = Image.new("RGB", (w * len(images), h + LABEL), (245, 245, 245))
    draw = ImageDraw.Draw(out)
    for k, (img, label) in enumerate(zip(images, labels, strict=True)):
        out.paste(Image.fromarray(img), (k * w, LABEL))
        draw.text((k * w + 6, 5), label, fill=(0, 0, 0))
    return out


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    with RenderService() as svc:
        def render(values, **kw):
            return svc.render(RenderRequest.of(values, **kw)).image

        faces = []
        for word in WORDS:
            img = render(centres(word), size=320)
            Image.fromarray(img).save(OUT / f"{word}.png")
            faces.append(img)
        strip(faces, list(WORDS)).save(OUT / "overview.png")
        Image.fromarray(render(centres("depressed"), size=320, mode="pair", view="three-quarter")).save(
            OUT / "depressed_pair_three-quarter.png")
        Image.fromarray(render(centres("surprise"), size=320, mode="heatmap")).save(OUT / "surprise_heatmap.png")
        # wrinkles: each archetype that makes folds, without and with them
        shown = [("surprise", centres("surprise")), ("anger", centres("anger")), ("joy", centres("joy")),
                 ("disgust-1", profile("disgust-1"))]
        pairs = []
        for _name, values in shown:
            pairs += [render(values, size=320, wrinkles=False), render(values, size=320)]
        labels = [f"{n} {w}" for n, _ in shown for w in ("--no-wrinkles", "wrinkles")]
        strip(pairs, labels).save(OUT / "wrinkles_before_after.png")
        # the brows' strip in the three-quarter view, neutral and raised
        raised = {f: 250 for f in range(31, 37)}
        strip([render({}, size=320, view="three-quarter"), render(raised, size=320, view="three-quarter")],
              ["neutral, three-quarter", "brows raised 250 (31-36)"]).save(OUT / "brows_three-quarter.png")
        # both signs of the lid FAPs 19-22, and the paper's sadness-0, which uses the negative one
        lids = [render({}, size=320), render({19: 300, 20: 300, 21: 300, 22: 300}, size=320),
                render({19: -300, 20: -300, 21: -300, 22: -300}, size=320), render(profile("sadness-0"), size=320)]
        strip(lids, ["neutral", "19-22 = +300 (close)", "19-22 = -300 (open)", "sadness-0 (Table 2)"]).save(
            OUT / "lids_signs.png")
        # the mouth: teeth, gums and tongue
        mouth = [render(profile("surprise-1"), size=320, view="three-quarter"),
                 render({3: 600, 44: 500, 45: 300}, size=320), render({3: 600, 47: 25000, 43: -300}, size=320)]
        strip(mouth, ["surprise-1, three-quarter", "open, 44 = 500, 45 = 300", "open, 47 = 25000, 43 = -300"]).save(
            OUT / "mouth.png")
        # every FAP at its practical maximum and minimum (a .fap file with all of them)
        extremes = [render({f: i.practical_range[k] for f, i in FAPS.items() if i.practical_range
                            and i.practical_range[k] and not (i.unidirectional and i.practical_range[k] < 0)},
                           size=320) for k in (1, 0)]
        strip(extremes, ["every FAP at its practical maximum", "... minimum"]).save(OUT / "extremes.png")
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
