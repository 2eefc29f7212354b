"""The command line: everything the app does, scriptable and testable headless."""
