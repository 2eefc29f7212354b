"""Which archetype library the app uses: the files it was started with (the packaged library,
``--library``, ``--add-library``) plus the profiles corrected in the open database, so that a
profile an expert corrected in the editor is offered in the request form's pairs, used by
generate and listed in the editor the moment it is saved, and follows the database when another
one is opened. Qt-free; the controller calls it as its ``load_library``."""

from __future__ import annotations

from collections.abc import Callable

from ...core.library import Library
from ...core.revision import with_profiles
from .ports import StorePort


class LibrarySource:
    """Loads the library as the app uses it; ``store`` gives the database open now (None: none)."""

    def __init__(self, files: Library, store: Callable[[], StorePort | None]) -> None:
        self.files = files
        self.store = store

    def __call__(self) -> Library:
        """The files' library with the open database's corrected profiles added (a corrected
        profile that a loaded file holds already is not added twice)."""
        store = self.store()
        if store is None:
            return self.files
        return with_profiles(self.files, store.corrected_profiles(), "the review's corrected profiles")
