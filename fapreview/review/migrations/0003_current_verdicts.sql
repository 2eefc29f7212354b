-- Schema 3: listing 10,000 candidates with their status fast enough for the app (< 100 ms).
-- The verdict log stays the record; two tables derived from it are kept in step by a trigger in
-- the same transaction as each new verdict row, and `fapreview db check` recomputes them from the
-- log to prove it:
--   current_verdicts: each reviewer's latest row per target (sample_id 0 = the candidate itself);
--   tallies:          per target, how many current verdicts approve, reject, skip.
-- candidates.n_samples (fixed when the candidate is stored) and a narrow covering index keep the
-- listing off the pages of the large JSON columns.

CREATE TABLE current_verdicts (
    candidate_id INTEGER NOT NULL,
    sample_id    INTEGER NOT NULL,
    reviewer_id  INTEGER NOT NULL,
    verdict_id   INTEGER NOT NULL,
    verdict      TEXT,
    PRIMARY KEY (candidate_id, sample_id, reviewer_id)
) {{updated_in_place}};

CREATE TABLE tallies (
    candidate_id INTEGER NOT NULL,
    sample_id    INTEGER NOT NULL,
    approvals    INTEGER NOT NULL DEFAULT 0 CHECK (approvals >= 0),
    rejections   INTEGER NOT NULL DEFAULT 0 CHECK (rejections >= 0),
    skips        INTEGER NOT NULL DEFAULT 0 CHECK (skips >= 0),
    PRIMARY KEY (candidate_id, sample_id)
) {{updated_in_place}};

INSERT INTO current_verdicts (candidate_id, sample_id, reviewer_id, verdict_id, verdict)
SELECT v.candidate_id, coalesce(v.sample_id, 0), v.reviewer_id, v.id, v.verdict
FROM verdicts v
JOIN (SELECT max(id) AS id FROM verdicts GROUP BY candidate_id, coalesce(sample_id, 0), reviewer_id) AS latest
  ON latest.id = v.id;

INSERT INTO tallies (candidate_id, sample_id, approvals, rejections, skips)
SELECT candidate_id, sample_id, sum(CASE WHEN verdict = 'approve' THEN 1 ELSE 0 END),
       sum(CASE WHEN verdict = 'reject' THEN 1 ELSE 0 END), sum(CASE WHEN verdict = 'skip' THEN 1 ELSE 0 END)
FROM current_verdicts GROUP BY candidate_id, sample_id;

-- @sqlite
CREATE TRIGGER verdicts_keep_current AFTER INSERT ON verdicts
BEGIN
    -- the reviewer's previous verdict on this target leaves the tally...
    UPDATE tallies SET
        approvals  = approvals  - (p.verdict IS 'approve'),
        rejections = rejections - (p.verdict IS 'reject'),
        skips      = skips      - (p.verdict IS 'skip')
    FROM (SELECT verdict FROM current_verdicts
          WHERE candidate_id = NEW.candidate_id AND sample_id = coalesce(NEW.sample_id, 0)
            AND reviewer_id = NEW.reviewer_id) AS p
    WHERE tallies.candidate_id = NEW.candidate_id AND tallies.sample_id = coalesce(NEW.sample_id, 0);
    -- ...the new one replaces it...
    INSERT INTO current_verdicts (candidate_id, sample_id, reviewer_id, verdict_id, verdict)
    VALUES (NEW.candidate_id, coalesce(NEW.sample_id, 0), NEW.reviewer_id, NEW.id, NEW.verdict)
    ON CONFLICT (candidate_id, sample_id, reviewer_id)
    DO UPDATE SET verdict_id = excluded.verdict_id, verdict = excluded.verdict;
    -- ...and enters the tally.
    INSERT INTO tallies (candidate_id, sample_id, approvals, rejections, skips)
    VALUES (NEW.candidate_id, coalesce(NEW.sample_id, 0),
            NEW.verdict IS 'approve', NEW.verdict IS 'reject', NEW.verdict IS 'skip')
    ON CONFLICT (candidate_id, sample_id) DO UPDATE SET
        approvals  = approvals  + excluded.approvals,
        rejections = rejections + excluded.rejections,
        skips      = skips      + excluded.skips;
END;
-- @end
-- @postgresql
-- The same bookkeeping with the fewest statements, and safe when two connections judge at once:
-- a reviewer's row in current_verdicts is locked before it is changed, and a first verdict that
-- loses a race for its row goes round again as a change of mind. It runs as the owner (SECURITY
-- DEFINER), so that reviewers, who may only read tallies, need not be allowed to write them.
CREATE FUNCTION verdicts_keep_current() RETURNS trigger
LANGUAGE plpgsql SECURITY DEFINER SET search_path FROM CURRENT AS $$
DECLARE
    target bigint := coalesce(NEW.sample_id, 0);
    previous text;
BEGIN
    LOOP
        SELECT verdict INTO previous FROM current_verdicts
        WHERE candidate_id = NEW.candidate_id AND sample_id = target AND reviewer_id = NEW.reviewer_id
        FOR UPDATE;
        IF FOUND THEN
            -- the new verdict replaces the reviewer's previous one on this target...
            UPDATE current_verdicts SET verdict_id = NEW.id, verdict = NEW.verdict
            WHERE candidate_id = NEW.candidate_id AND sample_id = target AND reviewer_id = NEW.reviewer_id;
            -- ...which leaves the tally as the new one enters it
            IF previous IS DISTINCT FROM NEW.verdict THEN
                UPDATE tallies SET
                    approvals  = approvals  + (NEW.verdict IS NOT DISTINCT FROM 'approve')::integer
                                            - (previous IS NOT DISTINCT FROM 'approve')::integer,
                    rejections = rejections + (NEW.verdict IS NOT DISTINCT FROM 'reject')::integer
                                            - (previous IS NOT DISTINCT FROM 'reject')::integer,
                    skips      = skips      + (NEW.verdict IS NOT DISTINCT FROM 'skip')::integer
                                            - (previous IS NOT DISTINCT FROM 'skip')::integer
                WHERE candidate_id = NEW.candidate_id AND sample_id = target;
            END IF;
            RETURN NULL;
        END IF;
        -- the reviewer's first verdict on this target enters the tally
        INSERT INTO current_verdicts (candidate_id, sample_id, reviewer_id, verdict_id, verdict)
        VALUES (NEW.candidate_id, target, NEW.reviewer_id, NEW.id, NEW.verdict)
        ON CONFLICT (candidate_id, sample_id, reviewer_id) DO NOTHING;
        IF FOUND THEN
            INSERT INTO tallies (candidate_id, sample_id, approvals, rejections, skips)
            VALUES (NEW.candidate_id, target, (NEW.verdict IS NOT DISTINCT FROM 'approve')::integer,
                    (NEW.verdict IS NOT DISTINCT FROM 'reject')::integer,
                    (NEW.verdict IS NOT DISTINCT FROM 'skip')::integer)
            ON CONFLICT (candidate_id, sample_id) DO UPDATE SET
                approvals  = tallies.approvals  + excluded.approvals,
                rejections = tallies.rejections + excluded.rejections,
                skips      = tallies.skips      + excluded.skips;
            RETURN NULL;
        END IF;
    END LOOP;
END $$;
CREATE TRIGGER verdicts_keep_current AFTER INSERT ON verdicts
    FOR EACH ROW EXECUTE FUNCTION verdicts_keep_current();
-- @end
-- @readable current_verdicts tallies

ALTER TABLE candidates ADD COLUMN n_samples INTEGER NOT NULL DEFAULT 0;
UPDATE candidates SET n_samples = (SELECT count(*) FROM samples WHERE samples.candidate_id = candidates.id);
CREATE INDEX candidates_list ON candidates (id, request_id, key, pair_a1, pair_a2, k, l, n_samples);
