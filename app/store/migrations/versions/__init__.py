"""The revisions of the store's schema, one script each."""
