-- Schema 5: experts' corrections, kept as the verdicts are: never changed, on a server each one
-- under its own reviewer's name.
--
-- A revision corrects a stored candidate (the paper: "the profiles derived by the presented
-- system have to be animated for testing and correction purposes"). Its row is the record: the
-- parent candidate, the rules' candidate its chain starts from, the sample on screen, who, when,
-- why, the correction as asked, the FAP diff, the new ranges, trace and provenance, and the new
-- samples with the seed and sigma divisor that drew them. Storing the row makes its candidate in
-- the same statement: a trigger inserts a candidate of the parent's request (revision_id names
-- the revision; its key and name are the rules' candidate's with .rN, N the revision's id) and
-- its samples, so a revision is judged, counted and exported like any candidate, and a reviewer
-- who may not add candidates on a server may still add the revisions that make them. A copy of a
-- review brings the candidates along first, so the trigger leaves a revision whose candidate
-- exists already alone (candidates.revision_id is checked at commit for that reason).
--
-- A profile revision corrects a profile of the archetype library (the paper's sadness-0, say):
-- the profile as it was, the new ranges, who, when, why and the diff. Each row is a library
-- profile named ROOT.rN (fapreview.core.revision.corrected_profile), an emotion of its own that
-- takes the corrected archetype's place on the wheel.

CREATE TABLE revisions (
    id            {{id}},
    reviewer_id   INTEGER NOT NULL REFERENCES reviewers (id),
    parent_id     INTEGER NOT NULL REFERENCES candidates (id),
    root_id       INTEGER NOT NULL REFERENCES candidates (id),
    sample_id     INTEGER REFERENCES samples (id),
    created       TEXT NOT NULL,
    reason        TEXT NOT NULL CHECK (length(reason) > 0),
    correction    TEXT NOT NULL,
    changes       TEXT NOT NULL,
    faps          TEXT NOT NULL,
    trace         TEXT NOT NULL,
    provenance    TEXT NOT NULL,
    seed          INTEGER NOT NULL,
    sigma_divisor {{real}} NOT NULL CHECK (sigma_divisor > 0),
    samples       TEXT NOT NULL,
    uuid          TEXT NOT NULL UNIQUE
);
CREATE INDEX revisions_parent ON revisions (parent_id);
-- @append-only revisions by reviewer_id

ALTER TABLE candidates ADD COLUMN revision_id INTEGER REFERENCES revisions (id) DEFERRABLE INITIALLY DEFERRED;
CREATE UNIQUE INDEX candidates_revision ON candidates (revision_id);

CREATE TABLE profile_revisions (
    id          {{id}},
    reviewer_id INTEGER NOT NULL REFERENCES reviewers (id),
    created     TEXT NOT NULL,
    parent_name TEXT NOT NULL,
    parent      TEXT NOT NULL,
    faps        TEXT NOT NULL,
    reason      TEXT NOT NULL CHECK (length(reason) > 0),
    correction  TEXT NOT NULL,
    changes     TEXT NOT NULL,
    uuid        TEXT NOT NULL UNIQUE
);
-- @append-only profile_revisions by reviewer_id

-- @sqlite
CREATE TRIGGER revisions_check BEFORE INSERT ON revisions
BEGIN
    SELECT RAISE(ABORT, 'a revision names a sample of the candidate it corrects')
    WHERE NEW.sample_id IS NOT NULL
      AND (SELECT candidate_id FROM samples WHERE id = NEW.sample_id) IS NOT NEW.parent_id;
    SELECT RAISE(ABORT, 'a revision names the rules'' candidate its parent comes from')
    WHERE NEW.root_id IS NOT coalesce((SELECT r.root_id FROM candidates c JOIN revisions r
                                       ON r.id = c.revision_id WHERE c.id = NEW.parent_id),
                                      NEW.parent_id);
END;
CREATE TRIGGER revisions_make_candidate AFTER INSERT ON revisions
WHEN NOT EXISTS (SELECT 1 FROM candidates WHERE revision_id = NEW.id)
BEGIN
    INSERT INTO candidates (request_id, key, name, pair_a1, pair_a2, k, l, faps, trace,
                            provenance, n_samples, revision_id)
    SELECT p.request_id, r.key || '.r' || NEW.id, coalesce(r.name, r.key) || '.r' || NEW.id,
           p.pair_a1, p.pair_a2, p.k, p.l, NEW.faps, NEW.trace, NEW.provenance,
           json_array_length(NEW.samples), NEW.id
    FROM candidates p JOIN candidates r ON r.id = NEW.root_id WHERE p.id = NEW.parent_id;
    INSERT INTO samples (candidate_id, idx, seed, fap_values)
    SELECT c.id, CAST(s.key AS INTEGER), json_extract(s.value, '$.seed'),
           json_extract(s.value, '$.values')
    FROM candidates c JOIN json_each(NEW.samples) s WHERE c.revision_id = NEW.id;
END;
-- @end
-- @postgresql
-- The same as the owner (SECURITY DEFINER): a reviewer adds the revision, the function its
-- candidate and samples, which only the lead may add directly.
CREATE FUNCTION revisions_make_candidate() RETURNS trigger
LANGUAGE plpgsql SECURITY DEFINER SET search_path FROM CURRENT AS $$
DECLARE
    made bigint;
BEGIN
    IF NEW.sample_id IS NOT NULL AND (SELECT candidate_id FROM samples WHERE id = NEW.sample_id)
            IS DISTINCT FROM NEW.parent_id THEN
        RAISE EXCEPTION 'a revision names a sample of the candidate it corrects';
    END IF;
    IF NEW.root_id IS DISTINCT FROM coalesce((SELECT r.root_id FROM candidates c JOIN revisions r
                                              ON r.id = c.revision_id WHERE c.id = NEW.parent_id),
                                             NEW.parent_id) THEN
        RAISE EXCEPTION 'a revision names the rules'' candidate its parent comes from';
    END IF;
    IF EXISTS (SELECT 1 FROM candidates WHERE revision_id = NEW.id) THEN
        RETURN NULL;  -- a copy of a review brought its candidate along
    END IF;
    INSERT INTO candidates (request_id, key, name, pair_a1, pair_a2, k, l, faps, trace,
                            provenance, n_samples, revision_id)
    SELECT p.request_id, r.key || '.r' || NEW.id, coalesce(r.name, r.key) || '.r' || NEW.id,
           p.pair_a1, p.pair_a2, p.k, p.l, NEW.faps, NEW.trace, NEW.provenance,
           json_array_length(NEW.samples::json), NEW.id
    FROM candidates p JOIN candidates r ON r.id = NEW.root_id WHERE p.id = NEW.parent_id
    RETURNING id INTO made;
    INSERT INTO samples (candidate_id, idx, seed, fap_values)
    SELECT made, s.n - 1, (s.v ->> 'seed')::bigint, (s.v -> 'values')::text
    FROM json_array_elements(NEW.samples::json) WITH ORDINALITY AS s (v, n);
    RETURN NULL;
END $$;
CREATE TRIGGER revisions_make_candidate AFTER INSERT ON revisions
    FOR EACH ROW EXECUTE FUNCTION revisions_make_candidate();
-- @end
