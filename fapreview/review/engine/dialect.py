"""What differs between SQLite and PostgreSQL in the store's SQL, in one place.

The review SQL (``queries``, ``verdicts``, ``columns``, ``render_cache``) is written once, with
``?`` placeholders and constructs both engines share; a :class:`Dialect` turns it into what its
engine runs (PostgreSQL's ``%s``), renders the one construct that differs at query time (a list of
ids), and renders the migrations (``migrations/README.md``):

* tokens: ``{{id}}`` (an integer primary key the engine numbers), ``{{real}}`` (an 8-byte float),
  ``{{blob}}``, ``{{updated_in_place}}`` (the options of a small table whose rows are rewritten
  all the time: SQLite's ``WITHOUT ROWID``, PostgreSQL's room for in-place updates) and
  ``{{bytes HEX}}`` (a byte-string literal); and the
  word ``INTEGER`` in the shared text, which is SQLite's 64-bit integer: PostgreSQL's ``BIGINT``;
* blocks: lines between ``-- @sqlite`` (or ``-- @postgresql``) and ``-- @end`` exist for that
  engine only (triggers, whose languages differ);
* directives, one comment line each, expanded per engine by :meth:`Dialect.directive`:
  ``-- @append-only TABLE by COLUMN`` (no update, no delete: on both engines; on PostgreSQL also
  truncate refused, row-level security letting a reviewer insert rows only under their own
  reviewer id in COLUMN, every panel role reading, and a notification on insert),
  ``-- @lead-inserts TABLE...``, ``-- @readable TABLE...``, ``-- @cache TABLE...`` and
  ``-- @notify TABLE...`` (rights and notifications: PostgreSQL only; SQLite has one file and
  its ``data_version``), and ``-- @json TABLE COLUMN SHAPE`` (a row whose column is not JSON of
  that shape, one of :data:`SHAPES`, is refused at insert: on both engines).

The panel's rules of ``migrations/0007_panel_rules.sql`` changed what ``@append-only`` gives a
server: in the steps from that one on (``strict``), row-level security is forced on the owner too,
and a row's reviewer is the login role's (``session_user``). The steps before it render as they
always did, so that a shipped step keeps its effect.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Sequence
from typing import Any

#: The group roles of a panel on PostgreSQL (``fapreview db init-server`` creates them).
REVIEWER_ROLE = "fapreview_reviewer"
LEAD_ROLE = "fapreview_lead"
PANEL = f"{REVIEWER_ROLE}, {LEAD_ROLE}"
#: The channel on which PostgreSQL announces new rows (``NOTIFY``), the payload naming the table.
CHANNEL = "fapreview_changes"

_TOKEN = re.compile(r"\{\{(\w+)(?: ([0-9A-Fa-f]+))?\}\}")
_BLOCK = re.compile(r"^--\s*@(sqlite|postgresql|end)\s*$")
_DIRECTIVE = re.compile(r"^--\s*@(append-only|lead-inserts|readable|cache|notify|json)\s+(.+?)\s*$")
_APPEND_ONLY = re.compile(r"^(\w+) by (\w+)$")
_JSON = re.compile(r"^(\w+) (\w+) (\w+)$")

#: The shapes ``-- @json TABLE COLUMN SHAPE`` checks, as the refusal describes them. Each is what
#: fapreview's own readers take back (:mod:`fapreview.core.stored`, the study's records) and its
#: writers make; ``ranges`` and ``values`` within today's bounds (the ``fap_bounds`` table).
SHAPES: dict[str, str] = {
    "object": "a JSON object",
    "array": "a JSON array",
    "ranges": 'FAP ranges {"3": [lo, hi], ...}: FAPs 3-68 once each, whole numbers lo <= hi '
              "within each FAP's bound (not below 0 for a unidirectional FAP)",
    "values": 'FAP values {"3": v, ...}: FAPs 3-68 once each, whole numbers within each FAP\'s bound',
    "samples": 'samples [{"seed": n, "values": {"3": v, ...}}, ...]: whole numbers, each value '
               "within its FAP's bound",
    "settings": "a study's settings: mode still or clip, a list of choices (text), timing numbers",
}

# How SQLite tests each shape of the JSON text X (json_valid first: SQLite's other JSON functions
# raise on malformed text, and CASE is the one construct sure to test it first). A key must be the
# FAP's own number as fapreview writes it ("3", not "03" or "F3").
_FAP_KEY = "LEFT JOIN fap_bounds b ON CAST(b.fap AS TEXT) = e.key"
_ONCE_EACH = "(SELECT count(*) FROM json_each(X)) = (SELECT count(DISTINCT key) FROM json_each(X))"
_SQLITE_SHAPES: dict[str, str] = {
    "object": "json_type(X) = 'object'",
    "array": "json_type(X) = 'array'",
    "ranges": (
        "CASE WHEN json_type(X) = 'object' THEN EXISTS (SELECT 1 FROM json_each(X))"
        f" AND NOT EXISTS (SELECT 1 FROM json_each(X) e {_FAP_KEY} WHERE b.fap IS NULL"
        " OR CASE WHEN e.type = 'array' THEN json_array_length(e.value) != 2"
        " OR json_type(e.value, '$[0]') IS NOT 'integer' OR json_type(e.value, '$[1]') IS NOT 'integer'"
        " OR json_extract(e.value, '$[0]') > json_extract(e.value, '$[1]')"
        " OR json_extract(e.value, '$[0]') < CASE WHEN b.unidirectional = 1 THEN 0 ELSE -b.bound END"
        " OR json_extract(e.value, '$[1]') > b.bound ELSE 1 END)"
        f" AND {_ONCE_EACH} ELSE 0 END"),
    "values": (
        "CASE WHEN json_type(X) = 'object' THEN"
        f" NOT EXISTS (SELECT 1 FROM json_each(X) e {_FAP_KEY} WHERE b.fap IS NULL"
        " OR e.type IS NOT 'integer' OR abs(e.value) > b.bound)"
        f" AND {_ONCE_EACH} ELSE 0 END"),
    "samples": (
        "CASE WHEN json_type(X) = 'array' THEN NOT EXISTS (SELECT 1 FROM json_each(X) s WHERE"
        " CASE WHEN s.type = 'object' THEN json_type(s.value, '$.seed') IS NOT 'integer'"
        " OR json_type(s.value, '$.values') IS NOT 'object'"
        f" OR EXISTS (SELECT 1 FROM json_each(s.value, '$.values') e {_FAP_KEY}"
        " WHERE b.fap IS NULL OR e.type IS NOT 'integer' OR abs(e.value) > b.bound) ELSE 1 END)"
        " ELSE 0 END"),
    "settings": (
        "CASE WHEN json_type(X) = 'object' THEN coalesce(json_extract(X, '$.mode'), '') IN ('still', 'clip')"
        " AND json_type(X, '$.choices') IS 'array' AND json_array_length(X, '$.choices') > 0"
        " AND NOT EXISTS (SELECT 1 FROM json_each(X, '$.choices') WHERE type IS NOT 'text')"
        " AND coalesce(json_type(X, '$.timing'), 'null') IN ('null', 'object')"
        " AND coalesce(json_type(X, '$.timing.fps'), 'integer') = 'integer'"
        " AND NOT EXISTS (SELECT 1 FROM json_each(X, '$.timing') WHERE key IN ('onset', 'apex', 'offset')"
        " AND type NOT IN ('integer', 'real')) ELSE 0 END"),
}


class Dialect:
    """SQLite's dialect; :class:`PostgresDialect` overrides what PostgreSQL says differently."""

    name = "sqlite"
    types = {"id": "INTEGER PRIMARY KEY", "real": "REAL", "blob": "BLOB",
             "updated_in_place": "WITHOUT ROWID"}
    #: Words of the shared text (outside blocks) that this engine spells otherwise.
    words: dict[str, str] = {}

    def sql(self, text: str) -> str:
        """A statement of the review SQL (``?`` placeholders) as this engine takes it."""
        return text

    def in_ids(self, column: str, ids: Sequence[int] | None) -> tuple[str, tuple[Any, ...]]:
        """A filter `` AND column IN ids`` (none for None) as one parameter: no cap on the count."""
        if ids is None:
            return "", ()
        return f" AND {column} IN (SELECT value FROM json_each(?))", (json.dumps(list(ids)),)

    def bytes_literal(self, hex_digits: str) -> str:
        return f"X'{hex_digits.upper()}'"

    def executemany(self, raw: Any, sql: str, rows: Iterable[Sequence[Any]]) -> None:
        raw.executemany(sql, rows)

    def inserted_id(self, raw: Any, sql: str, args: Sequence[Any]) -> int:
        return int(raw.execute(sql, args).lastrowid)

    def follow_ids(self, table: str) -> str | None:
        """After rows were inserted with their ids given (a copy): what makes the engine number
        the next row after them (SQLite does by itself)."""
        return None

    def forced_tables(self, tx: Any) -> list[str]:
        """The tables whose row-level security holds their owner too (a file has none)."""
        return []

    # -- migrations -----------------------------------------------------------------------------

    def render(self, script: str, strict: bool = True) -> str:
        """A migration script as this engine runs it: blocks kept or dropped, directives expanded,
        tokens replaced. ``strict``: the step comes after the panel's rules (see the module's
        docstring); False for the steps before them."""
        out: list[str] = []
        block: str | None = None
        for number, line in enumerate(script.splitlines(), 1):
            marker = _BLOCK.match(line.strip())
            if marker:
                block = None if marker[1] == "end" else marker[1]
                continue
            if block is not None and block != self.name:
                continue
            directive = _DIRECTIVE.match(line.strip())
            if directive:
                out.append(self.directive(directive[1], directive[2], number, strict))
                continue
            if block is None:
                for word, spelled in self.words.items():
                    line = re.sub(rf"\b{word}\b", spelled, line)
            out.append(_TOKEN.sub(self._token, line))
        return "\n".join(out) + "\n"

    def _token(self, match: re.Match[str]) -> str:
        if match[1] == "bytes" and match[2]:
            return self.bytes_literal(match[2])
        if match[1] not in self.types:
            raise ValueError(f"unknown migration token {match[0]}")
        return self.types[match[1]]

    def directive(self, kind: str, args: str, line: int, strict: bool = True) -> str:
        """The SQL of one directive line (see the module's docstring)."""
        if kind == "append-only":
            table, _ = _append_only_args(args, line)
            return self.append_only(table)
        if kind == "json":
            return self.json_check(*_json_args(args, line))
        return ""

    def json_check(self, table: str, column: str, shape: str) -> str:
        """The trigger that refuses a row whose ``column`` is not JSON of ``shape``."""
        test = f"CASE WHEN json_valid(NEW.{column}) THEN {_SQLITE_SHAPES[shape]} ELSE 0 END"
        test = re.sub(r"\bX\b", f"NEW.{column}", test)
        return (f"CREATE TRIGGER {table}_{column}_json BEFORE INSERT ON {table}\n"
                f"WHEN NOT ({test})\nBEGIN\n"
                f"    SELECT RAISE(ABORT, '{_json_refusal(table, column, shape)}');\nEND;\n")

    def append_only(self, table: str) -> str:
        """The triggers that refuse every update and delete of ``table``'s rows."""
        message = _refusal(table)
        return "\n".join(
            f"CREATE TRIGGER {table}_no_{event.lower()} BEFORE {event} ON {table}\nBEGIN\n"
            f"    SELECT RAISE(ABORT, '{message}');\nEND;\n"
            for event in ("UPDATE", "DELETE"))


class PostgresDialect(Dialect):
    """PostgreSQL: ``%s`` placeholders, arrays for id lists, PL/pgSQL triggers and the rights of
    the panel's roles."""

    name = "postgresql"
    types = {"id": "BIGINT GENERATED BY DEFAULT AS IDENTITY PRIMARY KEY",
             "real": "DOUBLE PRECISION", "blob": "BYTEA", "updated_in_place": "WITH (fillfactor = 50)"}
    words = {"INTEGER": "BIGINT"}

    def __init__(self) -> None:
        self._cache: dict[str, str] = {}

    def sql(self, text: str) -> str:
        found = self._cache.get(text)
        if found is None:
            found = self._cache[text] = text.replace("%", "%%").replace("?", "%s")
        return found

    def in_ids(self, column: str, ids: Sequence[int] | None) -> tuple[str, tuple[Any, ...]]:
        if ids is None:
            return "", ()
        return f" AND {column} = ANY(?)", (list(ids),)

    def bytes_literal(self, hex_digits: str) -> str:
        return f"'\\x{hex_digits.lower()}'::bytea"

    def executemany(self, raw: Any, sql: str, rows: Iterable[Sequence[Any]]) -> None:
        raw.cursor().executemany(sql, rows)

    def inserted_id(self, raw: Any, sql: str, args: Sequence[Any]) -> int:
        return int(raw.execute(sql + " RETURNING id", args).fetchone()[0])

    def follow_ids(self, table: str) -> str | None:
        return (f"SELECT setval(pg_get_serial_sequence('{table}', 'id'), max(id)) FROM {table}"
                " HAVING max(id) IS NOT NULL")

    def forced_tables(self, tx: Any) -> list[str]:
        return [str(name) for (name,) in tx.rows(
            "SELECT relname FROM pg_class WHERE relforcerowsecurity"
            " AND relnamespace = current_schema()::regnamespace ORDER BY relname")]

    def directive(self, kind: str, args: str, line: int, strict: bool = True) -> str:
        if kind == "append-only":
            table, owner = _append_only_args(args, line)
            rights = self.owned_rows_strict if strict else self.owned_rows
            return self.append_only(table) + rights(table, owner) + self.notify(table)
        if kind == "json":
            return self.json_check(*_json_args(args, line))
        tables = [t.strip() for t in args.replace(",", " ").split()]
        render = {"lead-inserts": self.lead_inserts, "readable": self.readable,
                  "cache": self.cache, "notify": self.notify}[kind]
        return "".join(render(t) for t in tables)

    def append_only(self, table: str) -> str:
        message = _refusal(table)
        triggers = "".join(
            f"CREATE TRIGGER {table}_no_{event.lower()} BEFORE {event} ON {table}\n"
            f"    FOR EACH {'STATEMENT' if event == 'TRUNCATE' else 'ROW'}"
            f" EXECUTE FUNCTION fapreview_refuse('{message}');\n"
            for event in ("UPDATE", "DELETE", "TRUNCATE"))
        return _REFUSE_FUNCTION + triggers

    def owned_rows(self, table: str, owner: str) -> str:
        """Row-level security: every panel role reads; a reviewer inserts only rows whose
        ``owner`` column is their own reviewer id (the ``reviewers`` row named as their role)."""
        return (f"ALTER TABLE {table} ENABLE ROW LEVEL SECURITY;\n"
                f"CREATE POLICY {table}_read ON {table} FOR SELECT TO {PANEL} USING (true);\n"
                f"CREATE POLICY {table}_insert_own ON {table} FOR INSERT TO {REVIEWER_ROLE}\n"
                f"    WITH CHECK ({owner} IN (SELECT id FROM reviewers WHERE name = current_user));\n"
                f"GRANT SELECT ON {table} TO {PANEL};\nGRANT INSERT ON {table} TO {REVIEWER_ROLE};\n")

    def owned_rows_strict(self, table: str, owner: str) -> str:
        """:meth:`owned_rows` as from the panel's rules on: the reviewer is the login role's
        (``fapreview_me()``, by ``session_user``), and row-level security is forced on the owner,
        who reads every row and inserts none."""
        me = "(SELECT fapreview_me())"
        return (f"ALTER TABLE {table} ENABLE ROW LEVEL SECURITY;\n"
                f"ALTER TABLE {table} FORCE ROW LEVEL SECURITY;\n"
                f"CREATE POLICY {table}_read ON {table} FOR SELECT TO {PANEL} USING (true);\n"
                f"CREATE POLICY {table}_owner_reads ON {table} FOR SELECT"
                " USING ((SELECT fapreview_is_owner()));\n"
                f"CREATE POLICY {table}_insert_own ON {table} FOR INSERT TO {REVIEWER_ROLE}\n"
                f"    WITH CHECK ({owner} = {me});\n"
                f"GRANT SELECT ON {table} TO {PANEL};\nGRANT INSERT ON {table} TO {REVIEWER_ROLE};\n")

    def json_check(self, table: str, column: str, shape: str) -> str:
        return (f"CREATE TRIGGER {table}_{column}_json BEFORE INSERT ON {table}\n"
                f"    FOR EACH ROW WHEN (NOT fapreview_json_shape(NEW.{column}, '{shape}'))\n"
                f"    EXECUTE FUNCTION fapreview_refuse('{_json_refusal(table, column, shape)}');\n")

    def lead_inserts(self, table: str) -> str:
        return f"GRANT SELECT ON {table} TO {PANEL};\nGRANT INSERT ON {table} TO {LEAD_ROLE};\n"

    def readable(self, table: str) -> str:
        return f"GRANT SELECT ON {table} TO {PANEL};\n"

    def cache(self, table: str) -> str:
        return f"GRANT SELECT, INSERT, UPDATE, DELETE ON {table} TO {PANEL};\n"

    def notify(self, table: str) -> str:
        return (_NOTIFY_FUNCTION + f"CREATE TRIGGER {table}_notify AFTER INSERT ON {table}\n"
                f"    FOR EACH STATEMENT EXECUTE FUNCTION fapreview_notify();\n")


_REFUSE_FUNCTION = """CREATE OR REPLACE FUNCTION fapreview_refuse() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    RAISE EXCEPTION '%', TG_ARGV[0];
END $$;
"""

_NOTIFY_FUNCTION = f"""CREATE OR REPLACE FUNCTION fapreview_notify() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    PERFORM pg_notify('{CHANNEL}', TG_TABLE_NAME);
    RETURN NULL;
END $$;
"""


def _append_only_args(args: str, line: int) -> tuple[str, str]:
    match = _APPEND_ONLY.match(args)
    if not match:
        raise ValueError(f"line {line}: write '-- @append-only TABLE by COLUMN', not {args!r}")
    return match[1], match[2]


def _json_args(args: str, line: int) -> tuple[str, str, str]:
    match = _JSON.match(args)
    if not match or match[3] not in SHAPES:
        raise ValueError(f"line {line}: write '-- @json TABLE COLUMN SHAPE' with a shape of "
                         f"{', '.join(SHAPES)}, not {args!r}")
    return match[1], match[2], match[3]


def _json_refusal(table: str, column: str, shape: str) -> str:
    """What a refused row is told, as an SQL string's text (quotes doubled)."""
    return f"{table}.{column} is not what fapreview reads: {SHAPES[shape]}".replace("'", "''")


def _refusal(table: str) -> str:
    """'verdicts are append-only: record a new verdict instead' (the row's noun: the table's name
    without its plural s)."""
    return f"{table} are append-only: record a new {table[:-1] if table.endswith('s') else table} instead"


SQLITE = Dialect()
POSTGRESQL = PostgresDialect()
