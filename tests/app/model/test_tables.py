"""The app's fixed tables, without a window: shortcuts, list filters, and what errors say."""

from __future__ import annotations

from fapreview.app.model.controller import FILTERS
from fapreview.app.model.messages import message_for
from fapreview.app.model.shortcuts import SHORTCUTS
from fapreview.core.errors import FapreviewError


def test_reload_shortcut_is_listed():
    assert any(s.name == "reload" and "F5" in s.keys for s in SHORTCUTS)


def test_filters_exist_for_every_status():
    assert {"all", "approved", "rejected", "pending", "not judged by me"} <= set(FILTERS)


def test_messages_say_what_to_do():
    assert message_for(FapreviewError("x is wrong; do y")) == "x is wrong; do y"
    text = message_for(RuntimeError("eglInitialize failed: EGL_NOT_INITIALIZED"))
    assert "libegl1" in text
