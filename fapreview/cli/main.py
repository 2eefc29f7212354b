"""Entry point of ``fapreview``: one sub-command module per layer registers its commands.

Every failure the user can act on is a :class:`~fapreview.core.errors.FapreviewError` (or an
``OSError`` naming a file); both end as one line on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from ..core.errors import FapreviewError
from . import core_cmds, face_cmds, review_cmds, study_cmds
from .common import message_with_flags

MODULES = (core_cmds, face_cmds, review_cmds, study_cmds)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="fapreview",
        description="Generate, render, review and export intermediate MPEG-4 facial expressions.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in MODULES:
        module.register(sub)
    return parser


#: Options whose value may start with "-" (a point, a negative number, "-inf"): argparse would
#: read such a value as an option and answer with its usage instead of the command's own check.
VALUE_OPTIONS = ("--ae", "--length-factor", "--sigma-divisor", "--seed", "--samples", "--fps",
                 "--onset", "--apex", "--offset", "--heat-max", "--size", "--frame", "--sample",
                 "--candidate", "--values", "--seconds", "--request")


def join_negative_values(argv: Sequence[str]) -> list[str]:
    """``--ae -0.3,-2.5`` reads as an option to argparse; glue such values to their option."""
    out: list[str] = []
    it = iter(argv)
    for token in it:
        if token in VALUE_OPTIONS:
            value = next(it, None)
            out.append(token if value is None else f"{token}={value}")
        else:
            out.append(token)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(join_negative_values(sys.argv[1:] if argv is None else argv))
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:  # `fapreview ... | head`: the reader left, which is fine
        sys.stderr.close()
        return 0
    except FapreviewError as err:
        print(f"fapreview: error: {message_with_flags(err)}", file=sys.stderr)
        return 2
    except OSError as err:
        where = f" ({err.filename})" if getattr(err, "filename", None) else ""
        print(f"fapreview: error: {err.strerror or err}{where}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
