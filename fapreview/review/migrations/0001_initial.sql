-- Schema 1 of the fapreview review database: what was asked, what the rules made of it, and what
-- the experts said. JSON columns hold canonical JSON (sorted keys) in the shape of
-- fapreview.core.jsonio, so that a stored candidate can be turned back into the core's objects.

CREATE TABLE migrations (
    version INTEGER PRIMARY KEY,
    name    TEXT NOT NULL,
    applied TEXT NOT NULL
);

CREATE TABLE reviewers (
    id      INTEGER PRIMARY KEY,
    name    TEXT NOT NULL UNIQUE,
    created TEXT NOT NULL
);

-- One generation request: a term or a point (a, e), the archetype pair, the options, the digests
-- of the lexicon and library it was computed from, and the core's context (angles, t, r, w).
CREATE TABLE requests (
    id             INTEGER PRIMARY KEY,
    created        TEXT NOT NULL,
    created_by     INTEGER NOT NULL REFERENCES reviewers (id),
    term           TEXT,
    activation     REAL,
    evaluation     REAL,
    pair_a1        TEXT,
    pair_a2        TEXT,
    options        TEXT NOT NULL,
    lexicon_sha256 TEXT,
    library_sha256 TEXT,
    request        TEXT NOT NULL,
    context        TEXT NOT NULL DEFAULT '{}'
);

-- A candidate profile P_I^(m) from profile k of A1 and l of A2 (A2 and l are NULL for a word of
-- an archetype's own category): its ranges, the trace of each FAP, its name and provenance.
CREATE TABLE candidates (
    id         INTEGER PRIMARY KEY,
    request_id INTEGER NOT NULL REFERENCES requests (id),
    key        TEXT NOT NULL,
    name       TEXT,
    pair_a1    TEXT NOT NULL,
    pair_a2    TEXT,
    k          INTEGER NOT NULL,
    l          INTEGER,
    faps       TEXT NOT NULL,
    trace      TEXT NOT NULL,
    provenance TEXT NOT NULL DEFAULT '{}',
    UNIQUE (request_id, key)
);
CREATE INDEX candidates_request ON candidates (request_id);

-- A Gaussian sample of a candidate: the seed and the integer value of every FAP.
CREATE TABLE samples (
    id           INTEGER PRIMARY KEY,
    candidate_id INTEGER NOT NULL REFERENCES candidates (id),
    idx          INTEGER NOT NULL CHECK (idx >= 0),
    seed         INTEGER NOT NULL,
    fap_values   TEXT NOT NULL,
    UNIQUE (candidate_id, idx)
);

-- Append-only: each row is one act of one reviewer on one target (a candidate, or one sample of
-- it) and states the reviewer's resulting verdict on it. A change of mind is a new row that
-- supersedes the previous one; an undo is a new row (action 'undo') that restores what the undone
-- row replaced (verdict NULL: no verdict any more). The latest row per (reviewer, target) is the
-- reviewer's current verdict; the rest is history.
CREATE TABLE verdicts (
    id           INTEGER PRIMARY KEY,
    reviewer_id  INTEGER NOT NULL REFERENCES reviewers (id),
    candidate_id INTEGER NOT NULL REFERENCES candidates (id),
    sample_id    INTEGER REFERENCES samples (id),
    action       TEXT NOT NULL CHECK (action IN ('verdict', 'undo')),
    verdict      TEXT CHECK (verdict IN ('approve', 'reject', 'skip')),
    comment      TEXT,
    seconds      REAL CHECK (seconds IS NULL OR seconds >= 0),
    created      TEXT NOT NULL,
    supersedes   INTEGER REFERENCES verdicts (id),
    undoes       INTEGER UNIQUE REFERENCES verdicts (id),
    CHECK ((action = 'undo') = (undoes IS NOT NULL)),
    CHECK (action = 'undo' OR verdict IS NOT NULL)
);
CREATE INDEX verdicts_target ON verdicts (candidate_id, sample_id, reviewer_id, id);
CREATE INDEX verdicts_reviewer ON verdicts (reviewer_id, action, id);

CREATE TRIGGER verdicts_no_update BEFORE UPDATE ON verdicts
BEGIN
    SELECT RAISE(ABORT, 'verdicts are append-only: record a new verdict instead');
END;

CREATE TRIGGER verdicts_no_delete BEFORE DELETE ON verdicts
BEGIN
    SELECT RAISE(ABORT, 'verdicts are append-only: record a new verdict instead');
END;

CREATE TRIGGER verdicts_sample_of_candidate BEFORE INSERT ON verdicts
WHEN NEW.sample_id IS NOT NULL
     AND (SELECT candidate_id FROM samples WHERE id = NEW.sample_id) IS NOT NEW.candidate_id
BEGIN
    SELECT RAISE(ABORT, 'a sample verdict must name the candidate the sample belongs to');
END;
