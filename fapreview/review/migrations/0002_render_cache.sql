-- Schema 2: a cache of rendered PNGs, so that reopening a queue does not render every face again.
-- Keyed by what changes the picture: the sample, the view (front, left, ...), the pixel size and
-- the head (model name and digest). A cache, not a record: rows may be replaced or dropped.

CREATE TABLE renders (
    id        {{id}},
    sample_id INTEGER NOT NULL REFERENCES samples (id) ON DELETE CASCADE,
    view      TEXT NOT NULL,
    width     INTEGER NOT NULL CHECK (width > 0),
    height    INTEGER NOT NULL CHECK (height > 0),
    head      TEXT NOT NULL,
    png       {{blob}} NOT NULL CHECK (substr(png, 1, 8) = {{bytes 89504E470D0A1A0A}}),
    created   TEXT NOT NULL,
    UNIQUE (sample_id, view, width, height, head)
);
-- @cache renders
