//! Expression language (owned by the units/expr work).
