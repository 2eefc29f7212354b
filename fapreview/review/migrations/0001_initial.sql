-- Schema 1 of the fapreview review database: what was asked, what the rules made of it, and what
-- the experts said. JSON columns hold canonical JSON (sorted keys) in the shape of
-- fapreview.core.jsonio, so that a stored candidate can be turned back into the core's objects.
-- One script for both engines: its tokens in double braces, its blocks for one engine and its
-- directives (comment lines starting with an at sign) are rendered by fapreview/review/engine/dialect.py (see README.md in this folder).

CREATE TABLE migrations (
    version INTEGER PRIMARY KEY,
    name    TEXT NOT NULL,
    applied TEXT NOT NULL
);

CREATE TABLE reviewers (
    id      {{id}},
    name    TEXT NOT NULL UNIQUE,
    created TEXT NOT NULL
);

-- One generation request: a term or a point (a, e), the archetype pair, the options, the digests
-- of the lexicon and library it was computed from, and the core's context (angles, t, r, w).
CREATE TABLE requests (
    id             {{id}},
    created        TEXT NOT NULL,
    created_by     INTEGER NOT NULL REFERENCES reviewers (id),
    term           TEXT,
    activation     {{real}},
    evaluation     {{real}},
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
    id         {{id}},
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
    id           {{id}},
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
    id           {{id}},
    reviewer_id  INTEGER NOT NULL REFERENCES reviewers (id),
    candidate_id INTEGER NOT NULL REFERENCES candidates (id),
    sample_id    INTEGER REFERENCES samples (id),
    action       TEXT NOT NULL CHECK (action IN ('verdict', 'undo')),
    verdict      TEXT CHECK (verdict IN ('approve', 'reject', 'skip')),
    comment      TEXT,
    seconds      {{real}} CHECK (seconds IS NULL OR seconds >= 0),
    created      TEXT NOT NULL,
    supersedes   INTEGER REFERENCES verdicts (id),
    undoes       INTEGER UNIQUE REFERENCES verdicts (id),
    CHECK ((action = 'undo') = (undoes IS NOT NULL)),
    CHECK (action = 'undo' OR verdict IS NOT NULL)
);
CREATE INDEX verdicts_target ON verdicts (candidate_id, sample_id, reviewer_id, id);
CREATE INDEX verdicts_reviewer ON verdicts (reviewer_id, action, id);

-- @append-only verdicts by reviewer_id

-- @sqlite
CREATE TRIGGER verdicts_sample_of_candidate BEFORE INSERT ON verdicts
WHEN NEW.sample_id IS NOT NULL
     AND (SELECT candidate_id FROM samples WHERE id = NEW.sample_id) IS NOT NEW.candidate_id
BEGIN
    SELECT RAISE(ABORT, 'a sample verdict must name the candidate the sample belongs to');
END;
-- @end
-- @postgresql
CREATE FUNCTION verdicts_sample_of_candidate() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    IF (SELECT candidate_id FROM samples WHERE id = NEW.sample_id) IS DISTINCT FROM NEW.candidate_id THEN
        RAISE EXCEPTION 'a sample verdict must name the candidate the sample belongs to';
    END IF;
    RETURN NEW;
END $$;
CREATE TRIGGER verdicts_sample_of_candidate BEFORE INSERT ON verdicts
    FOR EACH ROW WHEN (NEW.sample_id IS NOT NULL) EXECUTE FUNCTION verdicts_sample_of_candidate();
-- Most rows undo nothing: the index that keeps undoes unique holds only the rows that do.
ALTER TABLE verdicts DROP CONSTRAINT verdicts_undoes_key;
CREATE UNIQUE INDEX verdicts_undoes ON verdicts (undoes) WHERE undoes IS NOT NULL;

-- Rights on a server (fapreview db init-server): the lead adds requests with their candidates and
-- samples, every panel role reads them, and a reviewer registers only under their own role's name.
COMMENT ON TABLE migrations IS 'fapreview review store';
ALTER TABLE reviewers ENABLE ROW LEVEL SECURITY;
CREATE POLICY reviewers_read ON reviewers FOR SELECT TO fapreview_reviewer, fapreview_lead USING (true);
CREATE POLICY reviewers_insert_self ON reviewers FOR INSERT TO fapreview_reviewer, fapreview_lead
    WITH CHECK (name = current_user);
GRANT INSERT ON reviewers TO fapreview_reviewer, fapreview_lead;
-- @end
-- @readable migrations reviewers
-- @lead-inserts requests candidates samples
-- @notify candidates
