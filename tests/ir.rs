//! ir integration tests.
