"""A reviewer's acts (verdicts and undos) on their way to the store, each with its own UUID, so
that none is lost or stored twice when the store cannot be reached for a while.

Every act gets a UUID when the reviewer makes it. When the store is out of reach
(:class:`~.ports.StoreOffline`), the act is kept, in order, and sent again with the same UUID once
the store answers: an act whose first attempt did reach the store (its acknowledgement lost on the
way back) is found by its UUID and not stored again. Acts are sent in the order they were made, so
an undo undoes what it was meant to. An act the store refuses for another reason (the server's
rights, a target that does not exist) is not retried: it is dropped and its refusal shown.
"""

from __future__ import annotations

import uuid as uuids
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

from ...core.errors import FapreviewError
from ...core.review_terms import Target, Verdict
from .ports import StoreOffline, StorePort


@dataclass
class Act:
    """One act of the reviewer: a verdict on ``target``, or an undo of their latest verdict.
    ``tried``: sent at least once, so it may be stored already (only its UUID can tell)."""

    kind: Literal["verdict", "undo"]
    reviewer: str
    target: Target | None = None
    verdict: Verdict | None = None
    comment: str | None = None
    seconds: float | None = None
    uuid: str = field(default_factory=lambda: str(uuids.uuid4()))
    tried: bool = False
    #: What the window showed for the target before the act (restored if it is taken back).
    before: Any = None

    def send(self, store: StorePort) -> Any:
        """Send it once (the store's answer: an undo gives what it undid, ``Undone``)."""
        self.tried = True
        if self.kind == "verdict":
            assert self.target is not None and self.verdict is not None
            return store.record(self.reviewer, self.target, self.verdict, self.comment,
                                self.seconds, uuid=self.uuid)
        return store.undo_last(self.reviewer, uuid=self.uuid)

    def text(self, describe: Callable[[Target], str]) -> str:
        """The act as people read it, its target named by ``describe`` (the controller's
        "depressed, sample 2"): the act alone holds only ids, and a sample's id is no number
        people count by."""
        if self.kind == "undo":
            return f"{self.reviewer}'s undo"
        where = "?" if self.target is None else describe(self.target)
        return f"{self.reviewer}'s {self.verdict} on {where}"


@dataclass
class Sent:
    """What one flush did: the acts stored (each with the store's answer), the refusals (act and
    message; not retried), and whether the store was still out of reach (acts are left)."""

    stored: list[tuple[Act, Any]] = field(default_factory=list)
    refused: list[tuple[Act, str]] = field(default_factory=list)
    offline: StoreOffline | None = None


class Outbox:
    """The acts not yet acknowledged by the store, oldest first."""

    def __init__(self) -> None:
        self.acts: list[Act] = []

    def __len__(self) -> int:
        return len(self.acts)

    def keep(self, act: Act) -> None:
        self.acts.append(act)

    def take_back(self, reviewer: str) -> Act | None:
        """Undo while the store is away: the reviewer's latest act, if it is a verdict that was
        never sent (so it is certainly not stored), is simply dropped and returned; otherwise
        None, and the undo is to be kept as an act of its own."""
        for act in reversed(self.acts):
            if act.reviewer == reviewer:
                if act.kind == "verdict" and not act.tried:
                    self.acts.remove(act)
                    return act
                return None
        return None

    def flush(self, store: StorePort) -> Sent:
        """Send the kept acts in order until one cannot reach the store."""
        done = Sent()
        while self.acts:
            act = self.acts[0]
            try:
                answer = act.send(store)
            except StoreOffline as err:
                done.offline = err
                return done
            except FapreviewError as err:
                done.refused.append((act, str(err)))
            else:
                done.stored.append((act, answer))
            self.acts.pop(0)
        return done
