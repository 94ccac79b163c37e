//! cli_allan integration tests.
