//! Units and dimensions (owned by the units/expr work).
