"""Sub-commands of the face layer (placeholder until that layer lands)."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    """Add this layer's sub-commands to the fapreview parser."""
