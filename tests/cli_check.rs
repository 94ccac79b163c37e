//! cli_check integration tests.
