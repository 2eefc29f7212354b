"""How the faces are drawn: the view, the heat map, the neutral face while Space is held, the
player whose reading of the values is shown, what the head cannot show, and the render key of a
face drawn so."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from ...core.errors import FapreviewError
from ...core.players import PLAYERS, Player, shown_by
from ...core.review_terms import VIEWS, Target, View
from .ports import Mode, RenderKey

#: Size in pixels of the review's large render (the compare grid asks for its own sizes).
MAIN_SIZE = 512


@dataclass
class Display:
    """What every face of the review is drawn with (changed by the keys V, H, Space, X)."""

    view: View = "front"
    heatmap: bool = False
    neutral: bool = False
    #: The faces are drawn as this player shows them ("xface": its lip partner rule applied).
    player: Player = "generic"
    #: FAP -> why the render service's head cannot show it (known once the service is up).
    cannot_show: Mapping[int, str] = field(default_factory=dict)
    main_size: int = MAIN_SIZE

    def set_view(self, view: View) -> None:
        if view not in VIEWS:
            raise FapreviewError(f"unknown view {view!r}")
        self.view = view

    def next_view(self) -> View:
        return VIEWS[(VIEWS.index(self.view) + 1) % len(VIEWS)]

    def set_player(self, player: Player) -> None:
        if player not in PLAYERS:
            raise FapreviewError(f"unknown player {player!r}")
        self.player = player

    def shown_values(self, values: Mapping[int, int]) -> dict[int, int]:
        """The values drawn for these: as the chosen player shows them."""
        return shown_by(self.player, values)

    def key(self, values: Mapping[int, int], target: Target, size: int | None = None,
            view: View | None = None, heatmap: bool | None = None) -> RenderKey:
        """The render of ``target``'s face (``values`` as stored), drawn as set now unless
        ``size``, ``view`` or ``heatmap`` say otherwise. A sample drawn as stored names its
        target, so that the store's render cache keeps it."""
        mode: Mode = "heatmap" if (self.heatmap if heatmap is None else heatmap) else "plain"
        cached = target.sample_index is not None and self.player == "generic"
        return RenderKey.of(self.shown_values(values), view or self.view, size or self.main_size,
                            mode, target if cached else None)

    def neutral_key(self, size: int | None = None) -> RenderKey:
        return RenderKey.neutral(self.view, size or self.main_size)
