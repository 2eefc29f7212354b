"""The arithmetic the web bundle's page and the import share, written twice (here and in
``assets/experiment.js``) and tested against each other in a real browser: a participant's orders
drawn from the seed recorded in their data, the opaque token of each trial, the study's digest,
and the sealing of each trial's word.

* **Orders.** The page draws a 32-bit seed per participant, feeds it to mulberry32 (a small
  public-domain generator: 32-bit state, ``Math.imul`` arithmetic that Python reproduces exactly)
  and shuffles with Fisher-Yates: the blind order of every trial, the attention check's place in
  it, then the informed order of the items. The import draws the same orders from the recorded
  seed and refuses data whose orders differ (edited data, or another bundle's).
* **Tokens.** A trial is named in the page by a token made from the study's digest and its
  number, so that nothing in the page counts items or groups them by candidate.
* **Sealing.** The page must hold each item's word for the informed phase, yet not show it during
  the blind phase. Each trial's kind and word are padded to one length and XOR-ed with a
  keystream drawn from the bundle's key and the trial's token: no word, no kind and no word's
  length can be read in the bundle's files, equal words give unequal text, and the script opens
  them only when the blind phase is over. It is obfuscation, not secrecy: the key is in the
  bundle, so a participant who reads the script can open them early (``docs/studies.md`` says
  what is and is not protected).
"""

from __future__ import annotations

import base64
import hashlib
from collections.abc import Sequence
from typing import Any

from ....core.datafile import dumps
from ..records import Study

#: The bundle's format; a change to the page's arithmetic is a new format.
FORMAT = "fapreview-web-study"
FORMAT_VERSION = 1
#: Bytes of a sealed trial (its kind and word as JSON, padded): longer than any word may be.
SEALED_BYTES = 128
_MASK = 0xFFFFFFFF


class Mulberry32:
    """mulberry32: a 32-bit generator, as the page's script has it."""

    def __init__(self, seed: int) -> None:
        self.state = seed & _MASK

    def next_u32(self) -> int:
        self.state = (self.state + 0x6D2B79F5) & _MASK
        t = self.state
        t = _imul(t ^ (t >> 15), t | 1)
        t ^= (t + _imul(t ^ (t >> 7), t | 61)) & _MASK
        return (t ^ (t >> 14)) & _MASK

    def random(self) -> float:
        return self.next_u32() / 4294967296

    def below(self, n: int) -> int:
        """A whole number 0..n-1 (``Math.floor(random() * n)`` in the page)."""
        return int(self.random() * n)

    def shuffle(self, values: Sequence[Any]) -> list[Any]:
        """Fisher-Yates from the end, as the page does it."""
        out = list(values)
        for i in range(len(out) - 1, 0, -1):
            j = self.below(i + 1)
            out[i], out[j] = out[j], out[i]
        return out


def _imul(a: int, b: int) -> int:
    return (a * b) & _MASK


def study_digest(study: Study) -> str:
    """SHA-256 of what the study is (its id, name, maker, seed, protocol, every trial's number,
    kind, word and values): the bundle carries it in every row of its data, and the import
    refuses data whose digest is another study's."""
    body = {"format": FORMAT, "version": FORMAT_VERSION, "id": study.id, "name": study.name,
            "created": study.created, "created_by": study.created_by, "seed": study.seed,
            "settings": study.settings.as_dict(),
            "trials": [[t.number, t.kind, t.intended, {str(f): v for f, v in sorted(t.values.items())}]
                       for t in study.trials]}
    return hashlib.sha256(dumps(body, None).encode("utf-8")).hexdigest()


def token(digest: str, number: int) -> str:
    """The opaque name of trial ``number`` in the page and its data."""
    return "t" + hashlib.sha256(f"{digest}:{number}".encode()).hexdigest()[:12]


def fnv1a(text: str) -> int:
    """FNV-1a, 32 bits, over the text's UTF-8 bytes: the keystream's seed."""
    h = 0x811C9DC5
    for byte in text.encode("utf-8"):
        h = ((h ^ byte) * 0x01000193) & _MASK
    return h


def _keystream(key: str, name: str, n: int) -> bytes:
    rng = Mulberry32(fnv1a(f"{key}:{name}"))
    return bytes(rng.next_u32() & 0xFF for _ in range(n))


def seal(key: str, name: str, kind: str, word: str) -> str:
    """Trial ``name``'s kind and word, padded to :data:`SEALED_BYTES` and XOR-ed (base64)."""
    plain = dumps({"k": kind, "w": word}, None).encode("utf-8")
    if len(plain) > SEALED_BYTES:
        raise ValueError(f"the word {word!r} is too long to seal")
    plain += b" " * (SEALED_BYTES - len(plain))
    stream = _keystream(key, name, len(plain))
    return base64.b64encode(bytes(a ^ b for a, b in zip(plain, stream, strict=True))).decode()


def unseal(key: str, name: str, sealed: str) -> dict[str, str]:
    """What :func:`seal` sealed (the tests open the bundle as a participant could)."""
    import json

    raw = base64.b64decode(sealed)
    stream = _keystream(key, name, len(raw))
    return dict(json.loads(bytes(a ^ b for a, b in zip(raw, stream, strict=True)).decode()))


def orders(seed: int, numbers: Sequence[int], items: Sequence[int]) -> tuple[list[int], int, list[int]]:
    """(blind order, attention check's place, informed order) for a participant's ``seed``: the
    page shuffles every trial (``numbers`` in number order), places the attention check after
    1..N-1 blind trials, and after the blind phase shuffles the items (``items``, number order)."""
    rng = Mulberry32(seed)
    blind = rng.shuffle(numbers)
    attention = 1 + rng.below(max(1, len(numbers) - 1))
    informed = rng.shuffle(items)
    return blind, attention, informed
