-- Schema 7: the panel's rules held by the store itself, whoever connects and however (the app, the
-- command line, psql). On both engines: a row that links to another row links only to its own
-- reviewer's (an undo undoes, a verdict or an answer supersedes, only its reviewer's own), a study
-- answer keeps the study's protocol (its own study's trial, the panel, a label of the choices,
-- blind answers final once all are in), and the JSON columns a reviewer or the lead fills are
-- refused unless fapreview can read them (`-- @json` lines below). The render cache is keyed by
-- a digest of what a picture shows, and a lead's "lead view" is recorded.
--
-- On a server, also: row-level security forced on the owner too (the owner is not a reviewer:
-- it reads everything, records nothing); identity is the login role (session_user), so SET ROLE
-- to a group role gains nothing; and blinding: until a reviewer has judged a target, their role
-- reads neither others' verdicts and comments on it nor its tally, and until they have answered
-- every trial of a study blind, neither the intended words nor which candidates its trials show;
-- others' answers once they have finished it. Leads read everything. docs/server.md says it all
-- in prose.

-- Each low-level FAP's bound (fapreview.core.values.BOUNDS, from the FAP table's practical ranges
-- times 8, or half a turn for a rotation) and whether it is unidirectional (the FAP table's
-- direction U), as of this schema: what a range or value that fapreview wrote stays within.
CREATE TABLE fap_bounds (
    fap            INTEGER PRIMARY KEY CHECK (fap BETWEEN 3 AND 68),
    bound          INTEGER NOT NULL CHECK (bound > 0),
    unidirectional INTEGER NOT NULL CHECK (unidirectional IN (0, 1))
);
INSERT INTO fap_bounds (fap, bound, unidirectional) VALUES
    (3, 8640, 1), (4, 4800, 0), (5, 14880, 0), (6, 4800, 0), (7, 4800, 0), (8, 4800, 0),
    (9, 4800, 0), (10, 14880, 0), (11, 14880, 0), (12, 4800, 0), (13, 4800, 0), (14, 4800, 1),
    (15, 8640, 0), (16, 8640, 0), (17, 8640, 0), (18, 3360, 0), (19, 8640, 0), (20, 8640, 0),
    (21, 4800, 0), (22, 4800, 0), (23, 314159, 0), (24, 314159, 0), (25, 314159, 0), (26, 314159, 0),
    (27, 4800, 0), (28, 4800, 0), (29, 8192, 0), (30, 8192, 0), (31, 7200, 0), (32, 7200, 0),
    (33, 7200, 0), (34, 7200, 0), (35, 7200, 0), (36, 7200, 0), (37, 7200, 0), (38, 7200, 0),
    (39, 7200, 0), (40, 7200, 0), (41, 7200, 1), (42, 7200, 1), (43, 8640, 0), (44, 8640, 0),
    (45, 8640, 0), (46, 8640, 0), (47, 314159, 1), (48, 314159, 0), (49, 314159, 0), (50, 314159, 0),
    (51, 4800, 0), (52, 14880, 0), (53, 4800, 0), (54, 4800, 0), (55, 4800, 0), (56, 4800, 0),
    (57, 14880, 0), (58, 14880, 0), (59, 4800, 0), (60, 4800, 0), (61, 4320, 0), (62, 4320, 0),
    (63, 5440, 0), (64, 7200, 0), (65, 7200, 0), (66, 7200, 0), (67, 7200, 0), (68, 7200, 0);

-- @postgresql
-- Who is asking, for the policies below. The reviewer is the login role's row (session_user, not
-- current_user: a lead who SETs ROLE to a group role is still themselves); the owner is the role
-- that owns the schema, which reads everything and, row-level security being forced, records
-- nothing (a copy into an empty review lifts it for its own transaction).
CREATE FUNCTION fapreview_me() RETURNS bigint
LANGUAGE sql STABLE SECURITY DEFINER SET search_path FROM CURRENT AS $$
    SELECT id FROM reviewers WHERE name = session_user
$$;
CREATE FUNCTION fapreview_is_owner() RETURNS boolean
LANGUAGE sql STABLE SET search_path FROM CURRENT AS $$
    SELECT coalesce((SELECT c.relowner = r.oid FROM pg_class c, pg_roles r
                     WHERE c.oid = to_regclass('migrations') AND r.rolname = current_user), false)
$$;
-- The targets whose verdicts, comments and tally the reviewer may read: as fapreview.core.blinding
-- says, a sample once they have a verdict on it or on its whole candidate, a candidate once they
-- have a verdict on it or on every one of its samples (sample_id 0: the candidate itself).
CREATE FUNCTION fapreview_revealed() RETURNS TABLE (candidate_id bigint, sample_id bigint)
LANGUAGE sql STABLE SECURITY DEFINER SET search_path FROM CURRENT AS $$
    WITH mine AS (SELECT cv.candidate_id, cv.sample_id FROM current_verdicts cv
                  WHERE cv.reviewer_id = fapreview_me() AND cv.verdict IS NOT NULL)
    SELECT m.candidate_id, m.sample_id FROM mine m
    UNION SELECT s.candidate_id, s.id FROM samples s JOIN mine m
                 ON m.candidate_id = s.candidate_id AND m.sample_id = 0
    UNION SELECT m.candidate_id, 0 FROM mine m JOIN candidates c ON c.id = m.candidate_id
          WHERE m.sample_id != 0 GROUP BY m.candidate_id, c.n_samples HAVING count(*) = c.n_samples
$$;
-- The studies whose blind phase the reviewer has finished (a blind answer to every trial): the
-- intended words and what each trial shows are theirs to read from then on.
CREATE FUNCTION fapreview_studies_unblinded() RETURNS SETOF bigint
LANGUAGE sql STABLE SECURITY DEFINER SET search_path FROM CURRENT AS $$
    SELECT t.study_id FROM study_trials t
    LEFT JOIN (SELECT DISTINCT trial_id FROM study_answers
               WHERE reviewer_id = fapreview_me() AND phase = 'blind') a ON a.trial_id = t.id
    GROUP BY t.study_id HAVING count(*) = count(a.trial_id)
$$;
-- The studies the reviewer has finished (every blind answer and every similarity in): the other
-- reviewers' answers are theirs to read from then on.
CREATE FUNCTION fapreview_studies_finished() RETURNS SETOF bigint
LANGUAGE sql STABLE SECURITY DEFINER SET search_path FROM CURRENT AS $$
    SELECT t.study_id FROM study_trials t
    GROUP BY t.study_id
    HAVING count(*) + sum(CASE WHEN t.kind = 'item' THEN 1 ELSE 0 END)
         = (SELECT count(*) FROM (SELECT DISTINCT a.trial_id, a.phase FROM study_answers a
                                  WHERE a.study_id = t.study_id AND a.reviewer_id = fapreview_me()) d)
$$;

-- What a JSON column must hold to be read by fapreview (the -- @json lines): the same shapes as
-- the SQLite triggers that fapreview/review/engine/dialect.py renders for those lines.
CREATE FUNCTION fapreview_json_int(v json) RETURNS boolean
LANGUAGE sql IMMUTABLE AS $$
    SELECT coalesce(json_typeof(v) = 'number' AND v::text ~ '^-?[0-9]{1,18}$', false)
$$;
CREATE FUNCTION fapreview_json_values(j json, ranges boolean) RETURNS boolean
LANGUAGE plpgsql STABLE SET search_path FROM CURRENT AS $$
DECLARE
    e record;
    b record;
    lo numeric;
    hi numeric;
    lowest numeric;
    n integer := 0;
BEGIN
    IF json_typeof(j) IS DISTINCT FROM 'object' THEN
        RETURN false;
    END IF;
    FOR e IN SELECT key, value FROM json_each(j) LOOP
        n := n + 1;
        SELECT bound, unidirectional INTO b FROM fap_bounds WHERE fap::text = e.key;
        IF NOT FOUND THEN
            RETURN false;
        END IF;
        IF ranges THEN
            IF json_typeof(e.value) IS DISTINCT FROM 'array' THEN
                RETURN false;
            END IF;
            IF json_array_length(e.value) != 2 OR NOT fapreview_json_int(e.value -> 0)
                    OR NOT fapreview_json_int(e.value -> 1) THEN
                RETURN false;
            END IF;
            lo := (e.value ->> 0)::numeric;
            hi := (e.value ->> 1)::numeric;
            lowest := -b.bound;
            IF b.unidirectional = 1 THEN
                lowest := 0;
            END IF;
            IF lo > hi OR hi > b.bound OR lo < lowest THEN
                RETURN false;
            END IF;
        ELSIF NOT fapreview_json_int(e.value) OR abs((e.value #>> '{}')::numeric) > b.bound THEN
            RETURN false;
        END IF;
    END LOOP;
    RETURN (NOT ranges OR n > 0) AND n = (SELECT count(DISTINCT key) FROM json_each(j));
END $$;
CREATE FUNCTION fapreview_json_shape(doc text, shape text) RETURNS boolean
LANGUAGE plpgsql STABLE SET search_path FROM CURRENT AS $$
DECLARE
    j json;
    s json;
    t json;
BEGIN
    BEGIN
        j := doc::json;
    EXCEPTION WHEN others THEN
        RETURN false;
    END;
    IF shape IN ('object', 'array') THEN
        RETURN json_typeof(j) = shape;
    ELSIF shape IN ('ranges', 'values') THEN
        RETURN fapreview_json_values(j, shape = 'ranges');
    ELSIF shape = 'samples' THEN
        IF json_typeof(j) IS DISTINCT FROM 'array' THEN
            RETURN false;
        END IF;
        FOR s IN SELECT value FROM json_array_elements(j) LOOP
            IF json_typeof(s) IS DISTINCT FROM 'object' THEN
                RETURN false;
            END IF;
            IF NOT fapreview_json_int(s -> 'seed') OR NOT fapreview_json_values(s -> 'values', false) THEN
                RETURN false;
            END IF;
        END LOOP;
        RETURN true;
    ELSIF shape = 'settings' THEN
        IF json_typeof(j) IS DISTINCT FROM 'object' OR json_typeof(j -> 'choices') IS DISTINCT FROM 'array' THEN
            RETURN false;
        END IF;
        t := j -> 'timing';
        RETURN coalesce(j ->> 'mode', '') IN ('still', 'clip')
           AND json_array_length(j -> 'choices') > 0
           AND NOT EXISTS (SELECT 1 FROM json_array_elements(j -> 'choices') c
                           WHERE json_typeof(c) IS DISTINCT FROM 'string')
           AND (t IS NULL OR json_typeof(t) = 'null' OR (json_typeof(t) = 'object'
                AND (t -> 'fps' IS NULL OR fapreview_json_int(t -> 'fps'))
                AND NOT EXISTS (SELECT 1 FROM json_each(t) x WHERE x.key IN ('onset', 'apex', 'offset')
                                AND json_typeof(x.value) IS DISTINCT FROM 'number')));
    END IF;
    RAISE EXCEPTION 'unknown JSON shape %', shape;
END $$;
-- @end

-- An undo undoes a verdict of its own reviewer on the same target; a verdict or an undo
-- supersedes only an earlier row of its own reviewer on the same target. (A forged undo of
-- another reviewer's verdict would make their next undo skip it and history lie.)
-- @sqlite
CREATE TRIGGER verdicts_own_links BEFORE INSERT ON verdicts
BEGIN
    SELECT RAISE(ABORT, 'an undo undoes a verdict of its own reviewer on the same target')
    WHERE NEW.undoes IS NOT NULL AND NOT EXISTS (
        SELECT 1 FROM verdicts v WHERE v.id = NEW.undoes AND v.action = 'verdict'
           AND v.reviewer_id = NEW.reviewer_id AND v.candidate_id = NEW.candidate_id
           AND v.sample_id IS NEW.sample_id);
    SELECT RAISE(ABORT, 'a verdict supersedes only an earlier verdict of its own reviewer on the same target')
    WHERE NEW.supersedes IS NOT NULL AND NOT EXISTS (
        SELECT 1 FROM verdicts v WHERE v.id = NEW.supersedes AND v.reviewer_id = NEW.reviewer_id
           AND v.candidate_id = NEW.candidate_id AND v.sample_id IS NEW.sample_id);
END;
-- @end
-- @postgresql
-- As the owner (SECURITY DEFINER), so that the rows looked at are there whatever the inserting
-- role may read; each test names the new row's own reviewer and target.
CREATE FUNCTION verdicts_own_links() RETURNS trigger
LANGUAGE plpgsql SECURITY DEFINER SET search_path FROM CURRENT AS $$
BEGIN
    IF NEW.undoes IS NOT NULL AND NOT EXISTS (
            SELECT 1 FROM verdicts v WHERE v.id = NEW.undoes AND v.action = 'verdict'
               AND v.reviewer_id = NEW.reviewer_id AND v.candidate_id = NEW.candidate_id
               AND v.sample_id IS NOT DISTINCT FROM NEW.sample_id) THEN
        RAISE EXCEPTION 'an undo undoes a verdict of its own reviewer on the same target';
    END IF;
    IF NEW.supersedes IS NOT NULL AND NOT EXISTS (
            SELECT 1 FROM verdicts v WHERE v.id = NEW.supersedes AND v.reviewer_id = NEW.reviewer_id
               AND v.candidate_id = NEW.candidate_id AND v.sample_id IS NOT DISTINCT FROM NEW.sample_id) THEN
        RAISE EXCEPTION 'a verdict supersedes only an earlier verdict of its own reviewer on the same target';
    END IF;
    RETURN NEW;
END $$;
CREATE TRIGGER verdicts_own_links BEFORE INSERT ON verdicts
    FOR EACH ROW WHEN (NEW.undoes IS NOT NULL OR NEW.supersedes IS NOT NULL)
    EXECUTE FUNCTION verdicts_own_links();
-- @end

-- A study answer: to a trial of its own study; a correction of its own reviewer's earlier answer
-- to the same trial and phase; by a member of the study's panel (any reviewer when it has none);
-- a blind label from the study's choices; no informed answer to a control; and no correction of
-- a blind answer once every blind answer is in (the informed phase shows the intended words).
-- @sqlite
CREATE TRIGGER study_answers_rules BEFORE INSERT ON study_answers
BEGIN
    SELECT RAISE(ABORT, 'a study answer answers a trial of its own study')
    WHERE (SELECT study_id FROM study_trials WHERE id = NEW.trial_id) IS NOT NEW.study_id;
    SELECT RAISE(ABORT, 'a study answer corrects only an earlier answer of its own reviewer to the same item and phase')
    WHERE NEW.supersedes IS NOT NULL AND NOT EXISTS (
        SELECT 1 FROM study_answers a WHERE a.id = NEW.supersedes AND a.reviewer_id = NEW.reviewer_id
           AND a.trial_id = NEW.trial_id AND a.phase = NEW.phase);
    SELECT RAISE(ABORT, 'only a member of the study''s panel answers it')
    WHERE EXISTS (SELECT 1 FROM study_panel WHERE study_id = NEW.study_id)
      AND NOT EXISTS (SELECT 1 FROM study_panel p JOIN reviewers r ON r.name = p.name
                      WHERE p.study_id = NEW.study_id AND r.id = NEW.reviewer_id);
    SELECT RAISE(ABORT, 'a blind answer''s label is one of the study''s choices')
    WHERE NEW.phase = 'blind' AND NEW.label NOT IN (
        SELECT value FROM json_each((SELECT settings FROM studies WHERE id = NEW.study_id), '$.choices'));
    SELECT RAISE(ABORT, 'a control has no informed phase')
    WHERE NEW.phase = 'informed' AND (SELECT kind FROM study_trials WHERE id = NEW.trial_id) IS NOT 'item';
    SELECT RAISE(ABORT, 'blind answers are final once they are all in (the informed phase shows the intended words)')
    WHERE NEW.phase = 'blind' AND NEW.supersedes IS NOT NULL
      AND (SELECT count(DISTINCT trial_id) FROM study_answers WHERE study_id = NEW.study_id
             AND reviewer_id = NEW.reviewer_id AND phase = 'blind')
          >= (SELECT count(*) FROM study_trials WHERE study_id = NEW.study_id);
END;
-- @end
-- @postgresql
CREATE FUNCTION study_answers_rules() RETURNS trigger
LANGUAGE plpgsql SECURITY DEFINER SET search_path FROM CURRENT AS $$
BEGIN
    IF (SELECT study_id FROM study_trials WHERE id = NEW.trial_id) IS DISTINCT FROM NEW.study_id THEN
        RAISE EXCEPTION 'a study answer answers a trial of its own study';
    END IF;
    IF NEW.supersedes IS NOT NULL AND NOT EXISTS (
            SELECT 1 FROM study_answers a WHERE a.id = NEW.supersedes AND a.reviewer_id = NEW.reviewer_id
               AND a.trial_id = NEW.trial_id AND a.phase = NEW.phase) THEN
        RAISE EXCEPTION 'a study answer corrects only an earlier answer of its own reviewer to the same item and phase';
    END IF;
    IF EXISTS (SELECT 1 FROM study_panel WHERE study_id = NEW.study_id)
            AND NOT EXISTS (SELECT 1 FROM study_panel p JOIN reviewers r ON r.name = p.name
                            WHERE p.study_id = NEW.study_id AND r.id = NEW.reviewer_id) THEN
        RAISE EXCEPTION 'only a member of the study''s panel answers it';
    END IF;
    IF NEW.phase = 'blind' AND NEW.label NOT IN (
            SELECT json_array_elements_text(settings::json -> 'choices') FROM studies
            WHERE id = NEW.study_id) THEN
        RAISE EXCEPTION 'a blind answer''s label is one of the study''s choices';
    END IF;
    IF NEW.phase = 'informed' AND (SELECT kind FROM study_trials WHERE id = NEW.trial_id) IS DISTINCT FROM 'item' THEN
        RAISE EXCEPTION 'a control has no informed phase';
    END IF;
    IF NEW.phase = 'blind' AND NEW.supersedes IS NOT NULL
            AND (SELECT count(DISTINCT trial_id) FROM study_answers WHERE study_id = NEW.study_id
                   AND reviewer_id = NEW.reviewer_id AND phase = 'blind')
                >= (SELECT count(*) FROM study_trials WHERE study_id = NEW.study_id) THEN
        RAISE EXCEPTION 'blind answers are final once they are all in (the informed phase shows the intended words)';
    END IF;
    RETURN NEW;
END $$;
CREATE TRIGGER study_answers_rules BEFORE INSERT ON study_answers
    FOR EACH ROW EXECUTE FUNCTION study_answers_rules();
-- @end

-- What fapreview reads back from the rows that reviewers and the lead add by hand-made SQL as
-- easily as through fapreview: refused at insert unless it is that (db check finds older ones).
-- @json revisions faps ranges
-- @json revisions samples samples
-- @json revisions trace object
-- @json revisions provenance object
-- @json revisions correction object
-- @json revisions changes array
-- @json profile_revisions faps ranges
-- @json profile_revisions parent object
-- @json profile_revisions correction object
-- @json profile_revisions changes array
-- @json studies settings settings
-- @json study_trials fap_values values
-- @json study_trials source object

-- A trial as a reader may see it: on a server, what it shows is hidden (the intended word, the
-- candidate and sample, the source) until the reader's blind phase of its study is over; a lead
-- and the owner see it all. A file's reader reads it all.
-- @sqlite
CREATE VIEW study_trials_seen AS
SELECT id, study_id, number, kind, fap_values, candidate_id, sample_id, intended, source
FROM study_trials;
-- @end
-- @postgresql
CREATE VIEW study_trials_seen WITH (security_barrier) AS
SELECT t.id, t.study_id, t.number, t.kind, t.fap_values,
       CASE WHEN o.shown THEN t.candidate_id END AS candidate_id,
       CASE WHEN o.shown THEN t.sample_id END AS sample_id,
       CASE WHEN o.shown THEN t.intended END AS intended,
       CASE WHEN o.shown THEN t.source END AS source
FROM study_trials t
CROSS JOIN LATERAL (SELECT pg_has_role('fapreview_lead', 'MEMBER') OR fapreview_is_owner()
                           OR t.study_id IN (SELECT fapreview_studies_unblinded()) AS shown) o;
GRANT SELECT ON study_trials_seen TO fapreview_reviewer, fapreview_lead;
REVOKE SELECT ON study_trials FROM fapreview_reviewer;
GRANT SELECT ON study_trials TO fapreview_lead;
-- @end

-- The render cache, keyed by a digest of what a picture is a render of (the sample's values as
-- stored, the view, the size, the head and the render's options), which the store recomputes
-- and compares on every read; on a server each reviewer keeps their own renders (owner: their
-- role) and only a lead writes the shared ones (owner ''), so no reviewer chooses the faces
-- another judges. A cache, not a record: schema 2's rows are dropped.
DROP TABLE renders;
CREATE TABLE renders (
    id        {{id}},
    sample_id INTEGER NOT NULL REFERENCES samples (id) ON DELETE CASCADE,
    digest    TEXT NOT NULL CHECK (length(digest) = 64),
    owner     TEXT NOT NULL DEFAULT '',
    view      TEXT NOT NULL,
    width     INTEGER NOT NULL CHECK (width > 0),
    height    INTEGER NOT NULL CHECK (height > 0),
    head      TEXT NOT NULL,
    png       {{blob}} NOT NULL CHECK (substr(png, 1, 8) = {{bytes 89504E470D0A1A0A}}),
    created   TEXT NOT NULL,
    UNIQUE (digest, owner)
);
CREATE INDEX renders_sample ON renders (sample_id);

-- A lead turning the lead view on (shown 1: every verdict, status and answer) or off again, on
-- the record: who and when. Only a lead adds these rows on a server, under their own name.
CREATE TABLE lead_views (
    id          {{id}},
    reviewer_id INTEGER NOT NULL REFERENCES reviewers (id),
    shown       INTEGER NOT NULL CHECK (shown IN (0, 1)),
    created     TEXT NOT NULL,
    uuid        TEXT NOT NULL UNIQUE
);
-- @append-only lead_views by reviewer_id

-- @postgresql
-- The lead and the owner add requests and studies; a lead only under their own name.
CREATE FUNCTION fapreview_own_creation() RETURNS trigger
LANGUAGE plpgsql SET search_path FROM CURRENT AS $$
BEGIN
    IF NOT (fapreview_is_owner() OR (SELECT rolsuper FROM pg_roles WHERE rolname = current_user))
            AND NEW.created_by IS DISTINCT FROM fapreview_me() THEN
        RAISE EXCEPTION 'a lead adds % under their own name only', TG_TABLE_NAME;
    END IF;
    RETURN NEW;
END $$;
CREATE TRIGGER requests_own_creation BEFORE INSERT ON requests
    FOR EACH ROW EXECUTE FUNCTION fapreview_own_creation();
CREATE TRIGGER studies_own_creation BEFORE INSERT ON studies
    FOR EACH ROW EXECUTE FUNCTION fapreview_own_creation();

-- Only a lead records a lead view (the directive above let every reviewer insert their own).
DROP POLICY lead_views_insert_own ON lead_views;
CREATE POLICY lead_views_insert_own ON lead_views FOR INSERT TO fapreview_lead
    WITH CHECK (reviewer_id = (SELECT fapreview_me()));
REVOKE INSERT ON lead_views FROM fapreview_reviewer;
GRANT INSERT ON lead_views TO fapreview_lead;

-- Reviewers register only as their login role; the owner registers anyone (db grant).
DROP POLICY reviewers_insert_self ON reviewers;
CREATE POLICY reviewers_insert_self ON reviewers FOR INSERT TO fapreview_reviewer, fapreview_lead
    WITH CHECK (name = session_user);
CREATE POLICY reviewers_owner_reads ON reviewers FOR SELECT USING ((SELECT fapreview_is_owner()));
CREATE POLICY reviewers_owner_inserts ON reviewers FOR INSERT WITH CHECK ((SELECT fapreview_is_owner()));
ALTER TABLE reviewers FORCE ROW LEVEL SECURITY;

-- Schema 1-6's append-only tables get what the directive gives a table from schema 7 on: rows
-- inserted under the login role's own reviewer id, row-level security forced on the owner, who
-- reads them all. Verdicts and answers are read blind (below); the others by the whole panel.
DROP POLICY verdicts_insert_own ON verdicts;
DROP POLICY revisions_insert_own ON revisions;
DROP POLICY profile_revisions_insert_own ON profile_revisions;
DROP POLICY study_sessions_insert_own ON study_sessions;
DROP POLICY study_answers_insert_own ON study_answers;
CREATE POLICY verdicts_insert_own ON verdicts FOR INSERT TO fapreview_reviewer
    WITH CHECK (reviewer_id = (SELECT fapreview_me()));
CREATE POLICY revisions_insert_own ON revisions FOR INSERT TO fapreview_reviewer
    WITH CHECK (reviewer_id = (SELECT fapreview_me()));
CREATE POLICY profile_revisions_insert_own ON profile_revisions FOR INSERT TO fapreview_reviewer
    WITH CHECK (reviewer_id = (SELECT fapreview_me()));
CREATE POLICY study_sessions_insert_own ON study_sessions FOR INSERT TO fapreview_reviewer
    WITH CHECK (reviewer_id = (SELECT fapreview_me()));
CREATE POLICY study_answers_insert_own ON study_answers FOR INSERT TO fapreview_reviewer
    WITH CHECK (reviewer_id = (SELECT fapreview_me()));
CREATE POLICY verdicts_owner_reads ON verdicts FOR SELECT USING ((SELECT fapreview_is_owner()));
CREATE POLICY revisions_owner_reads ON revisions FOR SELECT USING ((SELECT fapreview_is_owner()));
CREATE POLICY profile_revisions_owner_reads ON profile_revisions FOR SELECT
    USING ((SELECT fapreview_is_owner()));
CREATE POLICY study_sessions_owner_reads ON study_sessions FOR SELECT
    USING ((SELECT fapreview_is_owner()));
CREATE POLICY study_answers_owner_reads ON study_answers FOR SELECT
    USING ((SELECT fapreview_is_owner()));
ALTER TABLE verdicts FORCE ROW LEVEL SECURITY;
ALTER TABLE revisions FORCE ROW LEVEL SECURITY;
ALTER TABLE profile_revisions FORCE ROW LEVEL SECURITY;
ALTER TABLE study_sessions FORCE ROW LEVEL SECURITY;
ALTER TABLE study_answers FORCE ROW LEVEL SECURITY;

-- Blinding. A lead reads every verdict, current verdict, tally and answer; a reviewer their own,
-- and others' on what they have judged (fapreview_revealed) or of studies they have finished.
DROP POLICY verdicts_read ON verdicts;
CREATE POLICY verdicts_read_lead ON verdicts FOR SELECT TO fapreview_lead USING (true);
CREATE POLICY verdicts_read_judged ON verdicts FOR SELECT TO fapreview_reviewer
    USING (reviewer_id = (SELECT fapreview_me())
           OR (candidate_id, coalesce(sample_id, 0)) IN (SELECT candidate_id, sample_id FROM fapreview_revealed()));
ALTER TABLE current_verdicts ENABLE ROW LEVEL SECURITY;
CREATE POLICY current_verdicts_read_lead ON current_verdicts FOR SELECT TO fapreview_lead USING (true);
CREATE POLICY current_verdicts_read_judged ON current_verdicts FOR SELECT TO fapreview_reviewer
    USING (reviewer_id = (SELECT fapreview_me())
           OR (candidate_id, sample_id) IN (SELECT candidate_id, sample_id FROM fapreview_revealed()));
ALTER TABLE tallies ENABLE ROW LEVEL SECURITY;
CREATE POLICY tallies_read_lead ON tallies FOR SELECT TO fapreview_lead USING (true);
CREATE POLICY tallies_read_judged ON tallies FOR SELECT TO fapreview_reviewer
    USING ((candidate_id, sample_id) IN (SELECT candidate_id, sample_id FROM fapreview_revealed()));
DROP POLICY study_answers_read ON study_answers;
CREATE POLICY study_answers_read_lead ON study_answers FOR SELECT TO fapreview_lead USING (true);
CREATE POLICY study_answers_read_finished ON study_answers FOR SELECT TO fapreview_reviewer
    USING (reviewer_id = (SELECT fapreview_me())
           OR study_id IN (SELECT fapreview_studies_finished()));

-- The render cache's rights: a reviewer's own renders, and the lead's shared ones.
ALTER TABLE renders ENABLE ROW LEVEL SECURITY;
CREATE POLICY renders_read ON renders FOR SELECT TO fapreview_reviewer, fapreview_lead
    USING (owner = '' OR owner = session_user);
CREATE POLICY renders_own ON renders FOR ALL TO fapreview_reviewer, fapreview_lead
    USING (owner = session_user) WITH CHECK (owner = session_user);
CREATE POLICY renders_shared ON renders FOR ALL TO fapreview_lead
    USING (owner = '') WITH CHECK (owner = '');
GRANT SELECT, INSERT, UPDATE, DELETE ON renders TO fapreview_reviewer, fapreview_lead;
GRANT SELECT ON fap_bounds TO fapreview_reviewer, fapreview_lead;
-- @end
