-- Reviewer names compared by the server itself as fapreview compares them (without case, in one
-- Unicode form: core/words.py), so that no role, however it connects, registers a second
-- spelling of a reviewer ("Alice" beside "alice", "josé" typed decomposed beside "josé" typed
-- composed): one person would have two names and two votes. The command line and the app already
-- map a name to its stored spelling; this holds a role that inserts its row with SQL to the same
-- rule. An SQLite file has no such function and no roles: the store's code holds the rule there.
-- Names already stored in two spellings stay (db check notes them); the database's owner, who
-- copies whole reviews in (db copy), may still bring such a pair along.
-- @postgresql
-- The key of a name: composed (NFC), case-folded as ICU does it (upper then lower, so that "ß"
-- and "SS" meet), composed again; lower(upper(...)) alone on a server without ICU or UTF-8.
CREATE FUNCTION fapreview_name_key(name TEXT) RETURNS TEXT
LANGUAGE plpgsql IMMUTABLE PARALLEL SAFE AS $$
BEGIN
    RETURN normalize(lower(upper(normalize(name, NFC) COLLATE "und-x-icu")), NFC);
EXCEPTION WHEN OTHERS THEN
    RETURN lower(upper(name));
END $$;
CREATE FUNCTION reviewers_one_spelling() RETURNS trigger
LANGUAGE plpgsql SECURITY DEFINER SET search_path FROM CURRENT AS $$
DECLARE
    other TEXT;
BEGIN
    IF session_user = (SELECT tableowner FROM pg_tables WHERE tablename = 'reviewers'
                       AND schemaname = current_schema()) THEN
        RETURN NEW;  -- the owner copying a review in, pairs and all
    END IF;
    SELECT r.name INTO other FROM reviewers r
     WHERE r.name <> NEW.name AND fapreview_name_key(r.name) = fapreview_name_key(NEW.name)
     ORDER BY r.id LIMIT 1;
    IF other IS NOT NULL THEN
        RAISE EXCEPTION 'the reviewer name % is the stored reviewer % spelled another way (names are compared without case and in one Unicode form): connect as %, or choose another name',
            NEW.name, other, other;
    END IF;
    RETURN NEW;
END $$;
CREATE TRIGGER reviewers_one_spelling BEFORE INSERT ON reviewers
    FOR EACH ROW EXECUTE FUNCTION reviewers_one_spelling();
-- @end
