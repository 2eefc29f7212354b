"""What the store needs from a database server, one module per engine: how a file or server is
checked and opened, the transaction discipline, how a migration's script is split and applied, and
how the engine's errors read to a reviewer. Only SQLite exists; the review SQL itself
(``queries``, ``verdicts``, ``columns``, ``render_cache``) is written in SQLite's dialect."""
