//! The front end: spec text → syntax tree, unit algebra and the expression language. It knows
//! nothing of checks, the IR or code generation.

pub mod convert;
pub mod expr;
pub mod files;
pub mod syntax;
pub mod units;
