-- Schema 6: recognition studies. A panel recognises the emotion of each face without being told
-- it (the blind phase), then, told the intended word, rates how similar the face is to it (the
-- informed phase, the paper's own test). The lead sets a study up once; each reviewer's trial
-- order and every answer are append-only rows, as the verdicts are.

-- A study: its name, who made it and when, the seed every reviewer's order comes from, and the
-- protocol as canonical JSON (still or clip, clip timing, the choice list, controls or not).
CREATE TABLE studies (
    id         {{id}},
    name       TEXT NOT NULL,
    created    TEXT NOT NULL,
    created_by INTEGER NOT NULL REFERENCES reviewers (id),
    seed       INTEGER NOT NULL CHECK (seed >= 0),
    settings   TEXT NOT NULL
);

-- What a study shows: an item (a stored candidate's sample, or a candidate's range centres when it
-- has no samples) or a control (an archetype profile of the library at its range centres, or the
-- neutral face). Numbered 1..N in an order shuffled by the study's seed, so that a number says
-- nothing of what it shows; the values shown and where they came from are kept with the trial.
CREATE TABLE study_trials (
    id           {{id}},
    study_id     INTEGER NOT NULL REFERENCES studies (id),
    number       INTEGER NOT NULL CHECK (number >= 1),
    kind         TEXT NOT NULL CHECK (kind IN ('item', 'control')),
    candidate_id INTEGER REFERENCES candidates (id),
    sample_id    INTEGER REFERENCES samples (id),
    intended     TEXT NOT NULL,
    fap_values   TEXT NOT NULL,
    source       TEXT NOT NULL,
    UNIQUE (study_id, number),
    CHECK ((kind = 'item') = (candidate_id IS NOT NULL))
);
CREATE INDEX study_trials_candidate ON study_trials (candidate_id, sample_id);

-- The panel, by name (a reviewer need not be registered yet); a study with no rows here is open
-- to every reviewer.
CREATE TABLE study_panel (
    study_id INTEGER NOT NULL REFERENCES studies (id),
    name     TEXT NOT NULL,
    PRIMARY KEY (study_id, name)
);

-- A reviewer's trial order, drawn once from the study's seed and their name when they start, and
-- kept: the blind phase (every trial once) and the informed phase (every item once).
CREATE TABLE study_sessions (
    id             {{id}},
    study_id       INTEGER NOT NULL REFERENCES studies (id),
    reviewer_id    INTEGER NOT NULL REFERENCES reviewers (id),
    seed           INTEGER NOT NULL,
    -- trial numbers in the order shown, as JSON lists
    blind_order    TEXT NOT NULL,
    informed_order TEXT NOT NULL,
    created        TEXT NOT NULL
);
CREATE UNIQUE INDEX study_sessions_once ON study_sessions (study_id, reviewer_id);
-- @append-only study_sessions by reviewer_id

-- One answer: blind (the label chosen, intensity 1-5, confidence 1-5) or informed (similarity to
-- the intended word, 1-7), with the seconds it took. A correction is a new row that supersedes
-- the answer it corrects; a second first answer to the same trial and phase is refused.
CREATE TABLE study_answers (
    id          {{id}},
    study_id    INTEGER NOT NULL REFERENCES studies (id),
    trial_id    INTEGER NOT NULL REFERENCES study_trials (id),
    reviewer_id INTEGER NOT NULL REFERENCES reviewers (id),
    phase       TEXT NOT NULL CHECK (phase IN ('blind', 'informed')),
    label       TEXT,
    intensity   INTEGER CHECK (intensity BETWEEN 1 AND 5),
    confidence  INTEGER CHECK (confidence BETWEEN 1 AND 5),
    similarity  INTEGER CHECK (similarity BETWEEN 1 AND 7),
    seconds     {{real}} CHECK (seconds IS NULL OR seconds >= 0),
    created     TEXT NOT NULL,
    supersedes  INTEGER UNIQUE REFERENCES study_answers (id),
    uuid        TEXT UNIQUE,
    CHECK (phase = 'informed' OR (label IS NOT NULL AND intensity IS NOT NULL
                                  AND confidence IS NOT NULL AND similarity IS NULL)),
    CHECK (phase = 'blind' OR (similarity IS NOT NULL AND label IS NULL AND intensity IS NULL
                               AND confidence IS NULL))
);
CREATE UNIQUE INDEX study_answers_first ON study_answers (trial_id, reviewer_id, phase)
    WHERE supersedes IS NULL;
CREATE INDEX study_answers_study ON study_answers (study_id, reviewer_id, id);
-- @append-only study_answers by reviewer_id

-- @lead-inserts studies study_trials study_panel
