"""Remake docs/engines-threejs.png (``python -m tools.make_engines_shot``): three.js in headless
Chromium drawing fapreview's .glb with one morph target at weight 1, beside fapreview's own render
of the same values (wrinkles off: the file has none), for three expressions.

The .glb is what ``fapreview fap convert`` makes of ``generate --json`` for each word (its
candidate 0 at the centres of its ranges); the viewer is the tests' (tests/engines/engine_helpers.py).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "engines"))

from engine_helpers import three_viewer

from fapreview.core.expressions import from_result
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.face.gltf import MorphTarget, build_head_glb
from fapreview.face.mesh import load_head
from fapreview.face.render import RenderRequest, RenderService
from fapreview.face.rig import build_rig
from fapreview.face.scene import AMBIENT, BACKGROUND, LIGHTS

OUT = ROOT / "docs" / "engines-threejs.png"
WORDS = ("surprise", "depressed", "joy")
SIZE, LABEL = 320, 22


def main() -> int:
    lexicon, library = load_lexicon(), load_library()
    expressions = [from_result(generate(Request(w, options=Options(samples=0)), lexicon, library))[0]
                   for w in WORDS]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "words.glb"
        path.write_bytes(build_head_glb(build_rig(load_head()), [MorphTarget(e.name, e.values)
                                                                 for e in expressions]).data)
        panels, labels = [], []
        with RenderService() as svc, three_viewer({"background": BACKGROUND, "ambient": AMBIENT,
                                                   "directional": LIGHTS}) as three:
            for e in expressions:
                panels += [three.shot(path, e.name, size=SIZE),
                           svc.render(RenderRequest.of(e.values, size=SIZE, wrinkles=False)).image]
                labels += [f"{e.name}: three.js", "fapreview"]
    sheet = Image.new("RGB", (SIZE * len(panels), SIZE + LABEL), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for k, (image, label) in enumerate(zip(panels, labels, strict=True)):
        sheet.paste(Image.fromarray(np.asarray(image)), (k * SIZE, LABEL))
        draw.text((k * SIZE + 6, 4), label, fill=(0, 0, 0))
    sheet.save(OUT, optimize=True)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
