"""Errors of the review store, each a :class:`FapreviewError` so that the command line and the app
show them as one line that says what is wrong, with which file, and what to do about it."""

from __future__ import annotations

from ..core.errors import FapreviewError


class StoreError(FapreviewError):
    """The review database cannot be used as asked."""


class NotAStoreError(StoreError):
    """The file is not a fapreview database: not SQLite at all, another program's SQLite file,
    empty, or cut short. The file is left exactly as it was."""


class DamagedStoreError(StoreError):
    """SQLite found the file damaged (a page it cannot read); ``fapreview db check`` says what
    is damaged and what to do."""


class SchemaTooNewError(StoreError):
    """The database was written by a newer fapreview; reading it with older code could lose data."""


class ReadOnlyStoreError(StoreError):
    """The database (or its folder) cannot be written, and the operation needs to write."""


class StoreBusyError(StoreError):
    """Another program held the database for longer than the store is willing to wait."""


class StoreUnavailableError(StoreError):
    """The review server cannot be reached, or the connection to it was lost during a call. What
    was acknowledged before is stored; the store reconnects on the next call, and a verdict sent
    again with the same UUID is stored once."""


class StoreRightsError(StoreError):
    """The server refused the operation to the role this store connects as (PostgreSQL's rights
    and row-level security), or rights were asked of an SQLite file, which has none."""


class PolicyError(StoreError, ValueError):
    """An approval policy that cannot be parsed."""


class ExportError(StoreError):
    """An export that could not be completed; nothing of it was left behind."""


class DuplicateRequestError(StoreError):
    """A request identical to one already stored (same word or point, pair, options, lexicon and
    library): its candidates and samples would be the same, seeds and all. ``request_id`` is the
    stored one, where the reviewer can go instead."""

    def __init__(self, message: str, request_id: int) -> None:
        super().__init__(message)
        self.request_id = request_id
