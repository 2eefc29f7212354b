-- The online raters' step: a study closed by its lead (every answer final, the report final),
-- and the answers of online raters brought home from the study's web bundle (`fapreview study
-- export-web`, then `study import`). Online raters are pseudonymous participants, kept apart from
-- the reviewers: a participant is a random id the page drew for one run, never a name, and never
-- a reviewer.
-- A closed study's intended words and answers are everybody's to read (the panel's blinding of
-- schema 7, fapreview_studies_unblinded() and fapreview_studies_finished(), extended below).

-- A closed study: when and by whom. One row per study, never changed; from then on no answer is
-- added to it (the triggers below) and no online run is imported into it.
CREATE TABLE study_closures (
    study_id  INTEGER PRIMARY KEY REFERENCES studies (id),
    closed    TEXT NOT NULL,
    closed_by INTEGER NOT NULL REFERENCES reviewers (id)
);

-- One run of the web bundle by one participant, as the lead imported it: the participant's
-- pseudonymous id and the run's id (both drawn by the page), the digest of the study the bundle
-- was made from, the participant's seed and the orders it gave (trial numbers, as JSON lists),
-- whether the attention check was passed (a failed run is kept apart: stored, reported, never
-- counted), the digest of the run's rows (a file imported twice is found by it, or by the run's
-- id), and where it came from.
CREATE TABLE online_runs (
    id             {{id}},
    study_id       INTEGER NOT NULL REFERENCES studies (id),
    participant    TEXT NOT NULL,
    run            TEXT NOT NULL UNIQUE,
    bundle         TEXT NOT NULL,
    seed           INTEGER NOT NULL CHECK (seed >= 0),
    blind_order    TEXT NOT NULL,
    informed_order TEXT NOT NULL,
    attention      TEXT NOT NULL CHECK (attention IN ('passed', 'failed')),
    data_digest    TEXT NOT NULL UNIQUE,
    source         TEXT NOT NULL,
    imported       TEXT NOT NULL,
    imported_by    INTEGER NOT NULL REFERENCES reviewers (id)
);
CREATE INDEX online_runs_study ON online_runs (study_id, id);

-- One answer of a run: blind (label, intensity 1-5, confidence 1-5) or informed (similarity 1-7),
-- with the seconds it took, as study_answers holds a reviewer's (a run is not corrected: the
-- page's last answer to a trial is the answer).
CREATE TABLE online_answers (
    id         {{id}},
    run_id     INTEGER NOT NULL REFERENCES online_runs (id),
    trial_id   INTEGER NOT NULL REFERENCES study_trials (id),
    phase      TEXT NOT NULL CHECK (phase IN ('blind', 'informed')),
    label      TEXT,
    intensity  INTEGER CHECK (intensity BETWEEN 1 AND 5),
    confidence INTEGER CHECK (confidence BETWEEN 1 AND 5),
    similarity INTEGER CHECK (similarity BETWEEN 1 AND 7),
    seconds    {{real}} CHECK (seconds IS NULL OR seconds >= 0),
    UNIQUE (run_id, trial_id, phase),
    CHECK (phase = 'informed' OR (label IS NOT NULL AND intensity IS NOT NULL
                                  AND confidence IS NOT NULL AND similarity IS NULL)),
    CHECK (phase = 'blind' OR (similarity IS NOT NULL AND label IS NULL AND intensity IS NULL
                               AND confidence IS NULL))
);

-- All three are a record: never changed, never deleted (as the answer log is). The directive's
-- column is whose row it is; an online answer belongs to its run, and the lead's policies below
-- replace the directive's reviewer's insert for all three.
-- @append-only study_closures by closed_by
-- @append-only online_runs by imported_by
-- @append-only online_answers by run_id
-- @json online_runs blind_order array
-- @json online_runs informed_order array

-- The directive's triggers say what the row is (a closure is not 'recorded again'): the same
-- names, which db check looks for, with these words.
-- @sqlite
DROP TRIGGER study_closures_no_update;
CREATE TRIGGER study_closures_no_update BEFORE UPDATE ON study_closures
BEGIN
    SELECT RAISE(ABORT, 'a closed study stays closed');
END;
DROP TRIGGER study_closures_no_delete;
CREATE TRIGGER study_closures_no_delete BEFORE DELETE ON study_closures
BEGIN
    SELECT RAISE(ABORT, 'a closed study stays closed');
END;
DROP TRIGGER online_runs_no_update;
CREATE TRIGGER online_runs_no_update BEFORE UPDATE ON online_runs
BEGIN
    SELECT RAISE(ABORT, 'online_runs are append-only: import a new run instead');
END;
DROP TRIGGER online_runs_no_delete;
CREATE TRIGGER online_runs_no_delete BEFORE DELETE ON online_runs
BEGIN
    SELECT RAISE(ABORT, 'online_runs are append-only: import a new run instead');
END;
DROP TRIGGER online_answers_no_update;
CREATE TRIGGER online_answers_no_update BEFORE UPDATE ON online_answers
BEGIN
    SELECT RAISE(ABORT, 'online_answers are append-only: import a new run instead');
END;
DROP TRIGGER online_answers_no_delete;
CREATE TRIGGER online_answers_no_delete BEFORE DELETE ON online_answers
BEGIN
    SELECT RAISE(ABORT, 'online_answers are append-only: import a new run instead');
END;
-- @end
-- @postgresql
DROP TRIGGER study_closures_no_update ON study_closures;
CREATE TRIGGER study_closures_no_update BEFORE UPDATE ON study_closures
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('a closed study stays closed');
DROP TRIGGER study_closures_no_delete ON study_closures;
CREATE TRIGGER study_closures_no_delete BEFORE DELETE ON study_closures
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('a closed study stays closed');
DROP TRIGGER study_closures_no_truncate ON study_closures;
CREATE TRIGGER study_closures_no_truncate BEFORE TRUNCATE ON study_closures
    FOR EACH STATEMENT EXECUTE FUNCTION fapreview_refuse('a closed study stays closed');
DROP TRIGGER online_runs_no_update ON online_runs;
CREATE TRIGGER online_runs_no_update BEFORE UPDATE ON online_runs
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('online_runs are append-only: import a new run instead');
DROP TRIGGER online_runs_no_delete ON online_runs;
CREATE TRIGGER online_runs_no_delete BEFORE DELETE ON online_runs
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('online_runs are append-only: import a new run instead');
DROP TRIGGER online_runs_no_truncate ON online_runs;
CREATE TRIGGER online_runs_no_truncate BEFORE TRUNCATE ON online_runs
    FOR EACH STATEMENT EXECUTE FUNCTION fapreview_refuse('online_runs are append-only: import a new run instead');
DROP TRIGGER online_answers_no_update ON online_answers;
CREATE TRIGGER online_answers_no_update BEFORE UPDATE ON online_answers
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('online_answers are append-only: import a new run instead');
DROP TRIGGER online_answers_no_delete ON online_answers;
CREATE TRIGGER online_answers_no_delete BEFORE DELETE ON online_answers
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('online_answers are append-only: import a new run instead');
DROP TRIGGER online_answers_no_truncate ON online_answers;
CREATE TRIGGER online_answers_no_truncate BEFORE TRUNCATE ON online_answers
    FOR EACH STATEMENT EXECUTE FUNCTION fapreview_refuse('online_answers are append-only: import a new run instead');
-- @end

-- A closed study takes no answer and no run.
-- @sqlite
CREATE TRIGGER study_answers_closed BEFORE INSERT ON study_answers
WHEN EXISTS (SELECT 1 FROM study_closures WHERE study_id = NEW.study_id)
BEGIN
    SELECT RAISE(ABORT, 'the study is closed: its answers are final');
END;
CREATE TRIGGER online_runs_closed BEFORE INSERT ON online_runs
WHEN EXISTS (SELECT 1 FROM study_closures WHERE study_id = NEW.study_id)
BEGIN
    SELECT RAISE(ABORT, 'the study is closed: its answers are final');
END;
-- @end
-- @postgresql
-- Checked as the owner (SECURITY DEFINER), so that it holds whatever a reviewer's role may read.
CREATE FUNCTION fapreview_refuse_closed() RETURNS trigger
LANGUAGE plpgsql SECURITY DEFINER SET search_path FROM CURRENT AS $$
BEGIN
    IF EXISTS (SELECT 1 FROM study_closures WHERE study_id = NEW.study_id) THEN
        RAISE EXCEPTION 'the study is closed: its answers are final';
    END IF;
    RETURN NEW;
END $$;
CREATE TRIGGER study_answers_closed BEFORE INSERT ON study_answers
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse_closed();
CREATE TRIGGER online_runs_closed BEFORE INSERT ON online_runs
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse_closed();

-- The lead closes studies and imports runs, under their own name; no reviewer inserts any.
DROP POLICY study_closures_insert_own ON study_closures;
DROP POLICY online_runs_insert_own ON online_runs;
DROP POLICY online_answers_insert_own ON online_answers;
CREATE POLICY study_closures_insert_lead ON study_closures FOR INSERT TO fapreview_lead
    WITH CHECK (closed_by = (SELECT fapreview_me()));
CREATE POLICY online_runs_insert_lead ON online_runs FOR INSERT TO fapreview_lead
    WITH CHECK (imported_by = (SELECT fapreview_me()));
CREATE POLICY online_answers_insert_lead ON online_answers FOR INSERT TO fapreview_lead
    WITH CHECK (run_id IN (SELECT id FROM online_runs WHERE imported_by = (SELECT fapreview_me())));
REVOKE INSERT ON study_closures, online_runs, online_answers FROM fapreview_reviewer;
GRANT INSERT ON study_closures, online_runs, online_answers TO fapreview_lead;

-- Blinding: a closure is everybody's to read (it unblinds); the online raters' runs and answers
-- are read as the lab panel's answers are, the lead's all along and a reviewer's once they have
-- finished the study (or it is closed).
DROP POLICY online_runs_read ON online_runs;
DROP POLICY online_answers_read ON online_answers;
CREATE POLICY online_runs_read_lead ON online_runs FOR SELECT TO fapreview_lead USING (true);
CREATE POLICY online_runs_read_finished ON online_runs FOR SELECT TO fapreview_reviewer
    USING (study_id IN (SELECT fapreview_studies_finished()));
CREATE POLICY online_answers_read_lead ON online_answers FOR SELECT TO fapreview_lead USING (true);
CREATE POLICY online_answers_read_finished ON online_answers FOR SELECT TO fapreview_reviewer
    USING (run_id IN (SELECT r.id FROM online_runs r
                      WHERE r.study_id IN (SELECT fapreview_studies_finished())));

-- A closed study is unblinded and finished for every reader: its answers are final, and its
-- report everybody's. (sight.py's two queries say the same for the store.)
CREATE OR REPLACE FUNCTION fapreview_studies_unblinded() RETURNS SETOF bigint
LANGUAGE sql STABLE SECURITY DEFINER SET search_path FROM CURRENT AS $$
    SELECT t.study_id FROM study_trials t
    LEFT JOIN (SELECT DISTINCT trial_id FROM study_answers
               WHERE reviewer_id = fapreview_me() AND phase = 'blind') a ON a.trial_id = t.id
    GROUP BY t.study_id HAVING count(*) = count(a.trial_id)
    UNION SELECT study_id FROM study_closures
$$;
CREATE OR REPLACE FUNCTION fapreview_studies_finished() RETURNS SETOF bigint
LANGUAGE sql STABLE SECURITY DEFINER SET search_path FROM CURRENT AS $$
    SELECT t.study_id FROM study_trials t
    GROUP BY t.study_id
    HAVING count(*) + sum(CASE WHEN t.kind = 'item' THEN 1 ELSE 0 END)
         = (SELECT count(*) FROM (SELECT DISTINCT a.trial_id, a.phase FROM study_answers a
                                  WHERE a.study_id = t.study_id AND a.reviewer_id = fapreview_me()) d)
    UNION SELECT study_id FROM study_closures
$$;

-- The items of study ``sid`` that the caller made a face of (their request's or revision's
-- candidate) or approves one of: what the check of an item's maker or approver joining an open
-- panel needs (fapreview.review.study.roles), read as the owner, and nothing more of what the
-- study shows, which the caller's role may not read (study_trials) during their blind phase.
CREATE FUNCTION fapreview_own_items(sid bigint) RETURNS TABLE (number bigint, candidate_id bigint,
                                                               sample_id bigint)
LANGUAGE sql STABLE SECURITY DEFINER SET search_path FROM CURRENT AS $$
    SELECT t.number, t.candidate_id, t.sample_id FROM study_trials t
    WHERE t.study_id = sid AND t.kind = 'item' AND t.candidate_id IN (
        SELECT c.id FROM candidates c JOIN requests q ON q.id = c.request_id
        WHERE q.created_by = fapreview_me()
        UNION SELECT c.id FROM candidates c JOIN revisions r ON r.id = c.revision_id
        WHERE r.reviewer_id = fapreview_me()
        UNION SELECT v.candidate_id FROM current_verdicts v
        WHERE v.reviewer_id = fapreview_me() AND v.verdict = 'approve')
$$;
-- @end
