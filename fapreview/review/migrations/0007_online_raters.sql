-- Schema 7: a study closed by its lead (every answer final, the report final), and the answers
-- of online raters brought home from the study's web bundle (`fapreview study export-web`, then
-- `study import`). Online raters are pseudonymous participants, kept apart from the reviewers:
-- a participant is a random id the page drew for one run, never a name, and never a reviewer.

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

-- The lead closes studies and imports runs; the panel reads.
-- @lead-inserts study_closures online_runs online_answers

-- All three are a record: never changed, never deleted (as the answer log is); and a closed
-- study takes no answer and no run.
-- @sqlite
CREATE TRIGGER study_closures_no_update BEFORE UPDATE ON study_closures
BEGIN
    SELECT RAISE(ABORT, 'a closed study stays closed');
END;
CREATE TRIGGER study_closures_no_delete BEFORE DELETE ON study_closures
BEGIN
    SELECT RAISE(ABORT, 'a closed study stays closed');
END;
CREATE TRIGGER online_runs_no_update BEFORE UPDATE ON online_runs
BEGIN
    SELECT RAISE(ABORT, 'online_runs are append-only: import a new run instead');
END;
CREATE TRIGGER online_runs_no_delete BEFORE DELETE ON online_runs
BEGIN
    SELECT RAISE(ABORT, 'online_runs are append-only: import a new run instead');
END;
CREATE TRIGGER online_answers_no_update BEFORE UPDATE ON online_answers
BEGIN
    SELECT RAISE(ABORT, 'online_answers are append-only: import a new run instead');
END;
CREATE TRIGGER online_answers_no_delete BEFORE DELETE ON online_answers
BEGIN
    SELECT RAISE(ABORT, 'online_answers are append-only: import a new run instead');
END;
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
CREATE TRIGGER study_closures_no_update BEFORE UPDATE ON study_closures
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('a closed study stays closed');
CREATE TRIGGER study_closures_no_delete BEFORE DELETE ON study_closures
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('a closed study stays closed');
CREATE TRIGGER study_closures_no_truncate BEFORE TRUNCATE ON study_closures
    FOR EACH STATEMENT EXECUTE FUNCTION fapreview_refuse('a closed study stays closed');
CREATE TRIGGER online_runs_no_update BEFORE UPDATE ON online_runs
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('online_runs are append-only: import a new run instead');
CREATE TRIGGER online_runs_no_delete BEFORE DELETE ON online_runs
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('online_runs are append-only: import a new run instead');
CREATE TRIGGER online_runs_no_truncate BEFORE TRUNCATE ON online_runs
    FOR EACH STATEMENT EXECUTE FUNCTION fapreview_refuse('online_runs are append-only: import a new run instead');
CREATE TRIGGER online_answers_no_update BEFORE UPDATE ON online_answers
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('online_answers are append-only: import a new run instead');
CREATE TRIGGER online_answers_no_delete BEFORE DELETE ON online_answers
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('online_answers are append-only: import a new run instead');
CREATE TRIGGER online_answers_no_truncate BEFORE TRUNCATE ON online_answers
    FOR EACH STATEMENT EXECUTE FUNCTION fapreview_refuse('online_answers are append-only: import a new run instead');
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
-- @end
