"""Remake the renders of docs/face.md and docs/renders/README.md.

    .venv/bin/python -m tools.make_renders                       # the guide's images, the "after" sheets
    PYTHONPATH=/path/to/main .venv/bin/python tools/make_renders.py --panels /tmp/before
    .venv/bin/python -m tools.make_renders --before /tmp/before  # ... and the before/after comparisons

Each image is what ``fapreview render`` makes for the same values (candidate 0 of a word at the
centres of its ranges is ``--sample 0``; a library profile at the centres of its ranges is
``--values`` with those centres), pasted side by side under a label strip; the docs say which
command gives each panel.

The comparisons of issue #19 (the twelve archetype profiles, front and three-quarter; close-ups of
the mouth's and the shading's faults) are made from *panels*: ``--panels DIR`` renders only those,
with whichever fapreview is imported, into DIR. Run so against another checkout (``PYTHONPATH``
first on the path: main's code, main's head and main's library), it gives the "before"; the normal
run renders the "after" in process and, given ``--before DIR``, pastes both into one image each.
Only public names of the face are used (``RenderService``, ``RenderRequest``, ``camera_pose``,
``FOV_DEGREES``, ``load_head``), which main has too.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from fapreview.core.faps import FAPS
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
try:
    from fapreview.core.profile import centre_values
except ImportError:  # --panels run with an older checkout first on the path (the "before")
    from fapreview.core.profile import centre, round_half_away

    def centre_values(faps: Mapping[int, tuple[float, float]]) -> dict[int, int]:
        return {f: round_half_away(centre(r)) for f, r in faps.items()}
from fapreview.face.mesh import load_head
from fapreview.face.render import FOV_DEGREES, RenderRequest, RenderService, camera_pose

OUT = Path(__file__).resolve().parents[1] / "docs" / "renders"
WORDS = ("joy", "sadness", "anger", "fear", "disgust", "surprise", "depressed", "suspicious")
LABEL = 22
#: The twelve archetype profiles of the packaged library, in its order.
ARCHETYPES = ("joy-0", "joy-1", "sadness-0", "sadness-1", "anger-0", "anger-1", "fear-0", "fear-1",
              "disgust-0", "disgust-1", "surprise-0", "surprise-1")
SHEET_SIZE = 256
CLOSE_SIZE = 1024
#: Regions of a close-up: centre (a feature point, or the mean of several) and half-extents (m).
REGIONS = {"mouth": (("8.1", "8.2"), (0.034, 0.022)), "eyes": (("3.5", "3.6"), (0.052, 0.019)),
           "nose": (("9.3", "4.1", "4.2"), (0.030, 0.034)), "forehead": (("4.1", "4.2"), (0.060, 0.030)),
           "cheeks": (("9.15", "8.2"), (0.058, 0.040))}
#: A close-up's margin round its region, as a share of its width.
CROP_PAD = 0.06
#: Where the forehead's box sits above the brows' inner points.
FOREHEAD_UP = 0.024
#: The close-ups: file stem, title, region, view, wrinkles, then (label, values) panels; values
#: are a library profile's name (the centres of its ranges), "word/candidate" (that candidate's
#: centres) or a mapping.
CLOSEUPS: tuple[tuple[str, str, str, str, bool, tuple[tuple[str, object], ...]], ...] = (
    ("lower_lip_v", "the lower lip's middle (no V beyond what the FAPs ask)", "mouth", "front", True,
     (("fear-0", "fear-0"), ("fear-1", "fear-1"), ("surprise-0", "surprise-0"), ("joy-1", "joy-1"))),
    ("upper_lip_m", "the raised upper lip (no M)", "mouth", "front", True,
     (("disgust-0", "disgust-0"), ("disgust-1", "disgust-1"), ("anger-0", "anger-0"))),
    ("bite", "teeth together behind parted lips; a smile's closed bite (no double row)", "mouth",
     "front", True,
     (("lips apart, jaw closed", {4: -250, 8: -250, 9: -250, 5: -300, 10: -300, 11: -300}),
      ("joy-0", "joy-0"), ("joy-1", "joy-1"))),
    ("open_jaw", "an open jaw (no tall grey fence of lower teeth)", "mouth", "front", True,
     (("surprise-0", "surprise-0"), ("surprise-1", "surprise-1"), ("fear-1", "fear-1"))),
    ("corners", "the lips' corners (no tooth slivers outside the opening)", "mouth", "front", True,
     (("sadness-1", "sadness-1"), ("depressed fear0+sadness1", "depressed/1"),
      ("sadness-0", "sadness-0"))),
    ("far_teeth", "three-quarter view: the far teeth, the far corner", "mouth", "three-quarter",
     True, (("surprise-1", "surprise-1"), ("joy-0", "joy-0"), ("fear-0", "fear-0"))),
    ("fear_lids", "fear-0's lids (the paper's values): the white of the eye, no grey ring", "eyes",
     "front", True, (("fear-0", "fear-0"), ("surprise-1", "surprise-1"))),
    ("nasolabial", "nasolabial folds: where the FAPs make them, ending where real ones end",
     "cheeks", "front", True,
     (("joy-0", "joy-0"), ("disgust-0", "disgust-0"), ("surprise-1", "surprise-1"),
      ("fear-1", "fear-1"))),
    ("nose", "disgust-1's nose (no box outline)", "nose", "front", True,
     (("disgust-1", "disgust-1"), ("disgust-0", "disgust-0"))),
    ("forehead", "forehead lines (not regular engraved grooves)", "forehead", "front", True,
     (("surprise-0", "surprise-0"), ("fear-1", "fear-1"), ("sadness-1", "sadness-1"))),
    ("under_lids", "under the lower lids as the cheek lifts, wrinkles off (no dark band)", "eyes",
     "front", False, (("joy-0", "joy-0"), ("joy-1", "joy-1"), ("disgust-1", "disgust-1"))),
)


def centres(word: str, candidate: int = 0) -> dict[int, int]:
    c = generate(Request(word, options=Options(samples=1)), load_lexicon(), load_library()).candidates[candidate]
    return centre_values(c.faps)


def profile(name: str) -> dict[int, int]:
    p = next(p for p in load_library().all_profiles() if p.name == name)
    return centre_values(p.faps)


def values_of(spec: object) -> dict[int, int]:
    if isinstance(spec, dict):
        return dict(spec)
    assert isinstance(spec, str)
    if "/" in spec:
        word, k = spec.split("/")
        return centres(word, int(k))
    return profile(spec)


def strip(images: list[np.ndarray], labels: list[str]) -> Image.Image:
    """Images side by side, each under its label."""
    w, h = images[0].shape[1], images[0].shape[0]
    out = Image.new("RGB", (w * len(images), h + LABEL), (245, 245, 245))
    draw = ImageDraw.Draw(out)
    for k, (img, label) in enumerate(zip(images, labels, strict=True)):
        out.paste(Image.fromarray(img), (k * w, LABEL))
        draw.text((k * w + 6, 5), label, fill=(0, 0, 0))
    return out


def grid(images: list[np.ndarray], labels: list[str], columns: int) -> Image.Image:
    rows = [strip(images[k:k + columns], labels[k:k + columns]) for k in range(0, len(images), columns)]
    out = Image.new("RGB", (rows[0].width, sum(r.height for r in rows)), (245, 245, 245))
    y = 0
    for r in rows:
        out.paste(r, (0, y))
        y += r.height
    return out


def titled(image: Image.Image, title: str) -> Image.Image:
    out = Image.new("RGB", (image.width, image.height + LABEL), (225, 225, 225))
    out.paste(image, (0, LABEL))
    ImageDraw.Draw(out).text((6, 5), title, fill=(0, 0, 0))
    return out


def stacked(parts: list[Image.Image]) -> Image.Image:
    out = Image.new("RGB", (max(p.width for p in parts), sum(p.height for p in parts)), (245, 245, 245))
    y = 0
    for p in parts:
        out.paste(p, (0, y))
        y += p.height
    return out


def crop_box(region: str, view: str, size: int) -> tuple[int, int, int, int]:
    """The pixel box of a region of the neutral head in ``view`` at ``size`` (the renderer's
    camera and field of view): the bounds of the projected skin inside the region's box (the
    skin, not a flat box: in three-quarter view the mouth's near corner lies further back)."""
    head = load_head()
    points, (hx, hy) = REGIONS[region]
    c = np.mean([head.point(fp) for fp in points], axis=0)
    if region == "forehead":
        c = c + [0.0, FOREHEAD_UP, 0.0]
    v = head.vertices
    inside = (np.abs(v[:, 0] - c[0]) < hx) & (np.abs(v[:, 1] - c[1]) < hy) & (v[:, 2] > c[2] - 0.04)
    cam = np.linalg.inv(camera_pose(head, view))
    f = 0.5 * size / math.tan(math.radians(FOV_DEGREES) / 2)
    q = v[inside] @ cam[:3, :3].T + cam[:3, 3]
    cols, rows = size / 2 + f * q[:, 0] / -q[:, 2], size / 2 - f * q[:, 1] / -q[:, 2]
    pad = CROP_PAD * (cols.max() - cols.min())
    return (int(cols.min() - pad), int(rows.min() - pad), int(cols.max() + pad),
            int(rows.max() + pad))


def render_panels(svc: RenderService, out: Path) -> None:
    """The comparison panels of the fapreview imported: the twelve archetypes' centres in both
    views, and each close-up's crops, as PNGs in ``out`` (and what made them, panels.json)."""
    out.mkdir(parents=True, exist_ok=True)
    import fapreview

    panels_meta: dict[str, dict[str, object]] = {}
    for view in ("front", "three-quarter"):
        for name in ARCHETYPES:
            img = svc.render(RenderRequest.of(profile(name), size=SHEET_SIZE, view=view)).image
            Image.fromarray(img).save(out / f"sheet_{view}_{name}.png")
    for stem, _title, region, view, wrinkles, panels in CLOSEUPS:
        box = crop_box(region, view, CLOSE_SIZE)
        for k, (label, spec) in enumerate(panels):
            values = values_of(spec)
            res = svc.render(RenderRequest.of(values, size=CLOSE_SIZE, view=view, wrinkles=wrinkles))
            Image.fromarray(res.image).crop(box).save(out / f"crop_{stem}_{k}.png")
            panels_meta[f"crop_{stem}_{k}"] = {"label": label, "values": values, "view": view,
                                                "wrinkles": wrinkles}
    meta = {"fapreview": str(Path(fapreview.__file__).resolve().parent), "panels": panels_meta}
    (out / "panels.json").write_text(json.dumps(meta, indent=1, default=str))


def compare(after: Path, before: Path | None) -> None:
    """The sheets (before and after, each view) and the close-ups (before above after)."""
    for view in ("front", "three-quarter"):
        for when, where in (("after", after), ("before", before)):
            if where is None:
                continue
            images = [np.asarray(Image.open(where / f"sheet_{view}_{n}.png")) for n in ARCHETYPES]
            titled(grid(images, list(ARCHETYPES), 6),
                   f"the twelve archetype profiles at their ranges' centres, {view}: {when}"
                   ).save(OUT / f"archetypes_{view}_{when}.png")
    if before is None:
        return
    for stem, title, _region, view, wrinkles, panels in CLOSEUPS:
        rows = []
        for when, where in (("before (main)", before), ("after", after)):
            images = [np.asarray(Image.open(where / f"crop_{stem}_{k}.png")) for k in range(len(panels))]
            labels = [f"{when}: {label}" for label, _ in panels]
            rows.append(strip(images, labels))
        note = "" if wrinkles else " (--no-wrinkles)"
        titled(stacked(rows), f"{title}, {view}{note}").save(OUT / f"closeup_{stem}.png")


def guide(svc: RenderService) -> None:
    """The user guide's images (docs/face.md)."""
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


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--panels", metavar="DIR", type=Path,
                    help="render only the comparison panels into DIR (for the 'before': run with "
                         "another checkout first on PYTHONPATH)")
    ap.add_argument("--before", metavar="DIR", type=Path,
                    help="panels made with --panels by the code before: paste before and after")
    args = ap.parse_args(argv)
    with RenderService() as svc:
        if args.panels is not None:
            render_panels(svc, args.panels)
            print(f"wrote the panels to {args.panels}")
            return 0
        OUT.mkdir(parents=True, exist_ok=True)
        guide(svc)
        with tempfile.TemporaryDirectory(prefix="fapreview-after-") as tmp:
            render_panels(svc, Path(tmp))
            compare(Path(tmp), args.before)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
