//! Rendered diagnostics of the bad-spec corpus (tests/bad/*.yaml), pinned by insta.
