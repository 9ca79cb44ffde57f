// Replaced by the harness sources.
