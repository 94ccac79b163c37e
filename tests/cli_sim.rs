//! cli_sim integration tests.
