"""Shared test set-up: Qt offscreen unless a test starts its own display, and fresh data."""

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
