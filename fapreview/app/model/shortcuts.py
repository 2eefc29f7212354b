"""Every keyboard shortcut, in one table: the window makes its actions from it and Help lists it,
so the help can never miss one. Plain data, so the table is checked without a window."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Shortcut:
    name: str  # the window's method / action name
    keys: tuple[str, ...]  # QKeySequence strings; the first is shown in menus
    text: str  # what it does, as Help shows it
    menu: str


SHORTCUTS: tuple[Shortcut, ...] = (
    Shortcut("approve", ("A",), "Approve the current sample", "Review"),
    Shortcut("reject", ("R",), "Reject the current sample", "Review"),
    Shortcut("skip", ("S",), "Skip the current sample (no opinion; counts as neither)", "Review"),
    Shortcut("undo", ("Ctrl+Z",), "Undo your latest verdict and go back to it (says which; asks "
             "first for one not given in this window); in the Correct tab, the newest edit",
             "Review"),
    Shortcut("next", ("Right",), "Next sample", "Review"),
    Shortcut("previous", ("Left",), "Previous sample", "Review"),
    Shortcut("next_candidate", ("Down",), "First sample of the next candidate", "Review"),
    Shortcut("previous_candidate", ("Up",), "First sample of the previous candidate", "Review"),
    Shortcut("comment_focus", ("C",), "Type a comment on this sample, stored with its verdict "
             "(Return or Esc: back)", "Review"),
    Shortcut("toggle_view", ("V",), "Front / three-quarter view", "View"),
    Shortcut("toggle_heatmap", ("H",), "Displacement heat map on / off", "View"),
    Shortcut("toggle_xface", ("X",), "The faces as Xface shows them (it fills a lip FAP that is 0 "
             "from its partner) / as stored", "View"),
    Shortcut("toggle_compare", ("G",), "Compare all samples of the candidate in a grid / back",
             "View"),
    Shortcut("play", ("P",), "Play / pause the sample as its onset-apex-offset animation (the "
             "animated .fap's frames)", "View"),
    Shortcut("toggle_context", ("K",), "Neutral face and the two parent profiles beside the "
             "candidate (the paper's Fig. 3) on / off", "View"),
    Shortcut("correct", ("E",), "Correct the candidate on screen (the Correct tab)", "Review"),
    Shortcut("toggle_lead_view", ("Ctrl+Shift+L",), "Lead view on / off, for a lead of the review "
             "(asked, and recorded): every status and verdict, also of what you have not judged "
             "(off: hidden until you judge it)", "View"),
    Shortcut("toggle_flicker", ("T",), "In the Correct tab: flick between the generated and the "
             "corrected face", "View"),
    Shortcut("generate", ("Ctrl+Return", "Ctrl+Enter"), "Generate candidates for the request",
             "Request"),
    Shortcut("find_word", ("Ctrl+F",), "Search the lexicon", "Request"),
    Shortcut("reload", ("F5",), "Reload candidates and verdicts from the database (other "
             "windows' changes also appear by themselves within seconds)", "File"),
    Shortcut("export", ("Ctrl+E",), "Export the approved profiles...", "File"),
    Shortcut("open_database", ("Ctrl+O",), "Open another database...", "File"),
    Shortcut("choose_reviewer", ("Ctrl+Shift+R",), "Change reviewer...", "File"),
    Shortcut("take_study", ("Ctrl+Shift+T",), "Take a recognition study, full screen (number "
             "keys answer, Backspace corrects, Esc leaves)...", "Study"),
    Shortcut("show_results", ("Ctrl+Shift+U",), "A study's results: rates, confusion, agreement "
             "(the Results tab)", "Study"),
    Shortcut("show_help", ("F1",), "This list of shortcuts", "Help"),
    Shortcut("close", ("Ctrl+Q",), "Quit (every verdict is already stored)", "File"),
)

#: Not an action (it acts while held), listed in Help all the same.
HELD: tuple[tuple[str, str], ...] = (
    ("Space (hold)", "Show the neutral face instead of the sample, while held"),
)

#: What the same keys do in the compare grid, listed in Help.
IN_GRID: tuple[tuple[str, str], ...] = (
    ("Arrows (compare grid)", "Move the selection: Left / Right one face, Up / Down one row"),
    ("A / R / S (compare grid)", "Approve / reject / skip the selected face (the selection "
     "stays on it, unless 'Move on after a verdict' is set)"),
    ("Return (compare grid)", "Enlarge the selected face in the review"),
)


def help_rows() -> list[tuple[str, str]]:
    """Help's (key, does) rows: the held Space key sits after the review's own keys."""
    rows = [(" or ".join(s.keys), s.text) for s in SHORTCUTS]
    return rows[:8] + list(HELD) + rows[8:] + list(IN_GRID)
