"""One error family for every layer, so the command line and the app can show any failure
as a one-line message (what is wrong and where) instead of a traceback."""

from __future__ import annotations


class FapreviewError(Exception):
    """A failure the user can act on; ``str(err)`` is the whole message.

    The message names no command-line flag, since the app shows it too; ``remedies`` names the
    options that answer it by their core names (``clamp``, ``fps=25``...), so that the command
    line can add its own flags (``--clamp``) and the app point at its own controls."""

    remedies: tuple[str, ...] = ()

    def answered_by(self, *remedies: str) -> FapreviewError:
        """This error, with the options that answer it (returned, for ``raise ... from``)."""
        self.remedies = tuple(remedies)
        return self


class ProfileError(FapreviewError, ValueError):
    """A profile or range that cannot be used (bad bounds, unknown FAP...)."""


class LexiconError(FapreviewError, ValueError):
    """A lexicon file or entry that cannot be used."""


class UnknownTermError(LexiconError, KeyError):
    """A word the lexicon does not hold; carries the nearest words as suggestions."""

    def __init__(self, term: str, suggestions: list[str]) -> None:
        self.term = term
        self.suggestions = suggestions
        hint = f"; did you mean {', '.join(suggestions)}?" if suggestions else ""
        super().__init__(f"unknown word {term!r}: it is not in the lexicon{hint}")

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0])


class UnknownTargetError(FapreviewError, KeyError):
    """A candidate or sample that is not there: a name of one that names none (``12/0``, ``x``),
    or an id the review does not hold."""

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0])


class LibraryError(FapreviewError, ValueError):
    """An archetype library file that cannot be used."""


class RuleError(FapreviewError, ValueError):
    """A request the rules cannot answer (a pair whose arc does not hold the point...)."""


class FapValueError(FapreviewError, ValueError):
    """A FAP value so far outside any plausible range that rendering it would only mislead."""


class FapFileError(FapreviewError, ValueError):
    """A malformed `.fap` file; the message names the file and the line."""

    def __init__(self, message: str, path: str | None = None, line: int | None = None) -> None:
        self.path = path
        self.line = line
        where = path or "<fap>"
        if line is not None:
            where = f"{where}:{line}"
        super().__init__(f"{where}: {message}")


class PlayerError(FapreviewError, ValueError):
    """What a player target cannot hold (another frame rate than Greta plays, more frames than
    VREng counts) or a player fapreview does not write for."""


#: How many characters of a value a message quotes at most.
BRIEF = 60


def brief(value: object, limit: int = BRIEF) -> str:
    """``repr(value)``, cut short, for quoting what a user gave in a one-line message (a hostile
    file may hold a megabyte where a word was expected)."""
    try:
        text = repr(value)
    except (ValueError, RecursionError):  # an integer too long to print, a list nested too deep
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."
