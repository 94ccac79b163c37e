//! The `sagnac` binary end to end.
