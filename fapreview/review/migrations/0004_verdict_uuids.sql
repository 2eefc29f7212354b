-- Schema 4: every new verdict carries an id its client made (a UUID, in its canonical text form),
-- unique in the log, so that a verdict sent again after a lost connection is stored once: when the
-- first attempt did commit, the second finds its row instead of adding one. Rows of schema 3 and
-- earlier have none (NULL; a unique index lets any number of NULLs be).

ALTER TABLE verdicts ADD COLUMN uuid TEXT;
CREATE UNIQUE INDEX verdicts_uuid ON verdicts (uuid);
