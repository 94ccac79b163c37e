//! One module per subcommand: its arguments and its `run`, which returns the command's
//! [`crate::Error`] instead of exiting. Commands never import each other; what they share is
//! in [`crate::steps`], [`crate::io`], [`crate::args`] and [`crate::spec`].

pub mod allan;
pub mod calibrate;
pub mod check;
pub mod compare;
pub mod compensate;
pub mod demo;
pub mod export;
pub mod gen_crate;
pub mod identify;
pub mod mc;
pub mod plan;
pub mod sim;
