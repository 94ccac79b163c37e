//! The one error of the kernel: a parameter that cannot be used.

/// A kernel parameter that cannot be used (the message names it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelError {
    /// The named parameter must be positive and finite.
    NotPositive(&'static str),
    /// The named parameter must be non-negative and finite.
    NotNonNegative(&'static str),
    /// The message says which range the parameter violates.
    OutOfRange(&'static str),
}

impl core::fmt::Display for KernelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            KernelError::NotPositive(what) => write!(f, "{what} must be positive and finite"),
            KernelError::NotNonNegative(what) => {
                write!(f, "{what} must be non-negative and finite")
            }
            KernelError::OutOfRange(what) => write!(f, "{what}"),
        }
    }
}

impl core::error::Error for KernelError {}
