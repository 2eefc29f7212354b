-- Rule sets (fapreview.core.ruleset): the rules' parameters as the lead fitted or chose them,
-- kept by name and digest so that the app's request form offers them and every request made
-- with one can be told by it. The digest covers what makes candidates (parameters, choices,
-- per-pair values); the body is the set's file, provenance included. A set is never changed:
-- a new fit is a new row (a name may have several, the latest is the one a name means).
-- Requests record the set they were made with in their own JSON (options.rules), so a request
-- made with a set stays readable however this table is copied.

CREATE TABLE rule_sets (
    id         {{id}},
    name       TEXT NOT NULL CHECK (length(name) BETWEEN 1 AND 64),
    digest     TEXT NOT NULL CHECK (length(digest) = 64),
    body       TEXT NOT NULL,
    created    TEXT NOT NULL,
    created_by INTEGER NOT NULL REFERENCES reviewers (id),
    UNIQUE (name, digest)
);

-- @sqlite
CREATE TRIGGER rule_sets_no_update BEFORE UPDATE ON rule_sets
BEGIN
    SELECT RAISE(ABORT, 'rule sets are never changed: store a new one instead');
END;
CREATE TRIGGER rule_sets_no_delete BEFORE DELETE ON rule_sets
BEGIN
    SELECT RAISE(ABORT, 'rule sets are never changed: store a new one instead');
END;
-- @end
-- @postgresql
CREATE TRIGGER rule_sets_no_update BEFORE UPDATE ON rule_sets
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('rule sets are never changed: store a new one instead');
CREATE TRIGGER rule_sets_no_delete BEFORE DELETE ON rule_sets
    FOR EACH ROW EXECUTE FUNCTION fapreview_refuse('rule sets are never changed: store a new one instead');
-- a lead stores a set under their own name only, as requests and studies (schema 7)
CREATE TRIGGER rule_sets_own_creation BEFORE INSERT ON rule_sets
    FOR EACH ROW EXECUTE FUNCTION fapreview_own_creation();
-- @end
-- On a server the lead stores rule sets (as requests: the lead generates), the panel reads them.
-- @lead-inserts rule_sets
