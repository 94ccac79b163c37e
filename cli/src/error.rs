//! The one error type of the commands; it owns the exit codes (README "The command line"):
//! 0 success, 1 the input is wrong, 2 usage, 3 an I/O or internal failure.

use std::process::ExitCode;

/// Why a command failed. The message is printed as `error: MESSAGE`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Error {
    /// The input is wrong: a spec, a recording, an argument's value (exit 1).
    Input(String),
    /// The arguments do not fit together (exit 2, like clap's own usage errors).
    Usage(String),
    /// Reading, writing or an internal failure (exit 3).
    Io(String),
    /// The reader of stdout closed the pipe (`sagnac … | head`): stop quietly (exit 0).
    StdoutClosed,
    /// The compiler's diagnostics are already printed (exit 1; 3 when the spec could not be
    /// read at all).
    Diagnosed {
        /// The spec file could not be read.
        unreadable: bool,
    },
}

impl Error {
    /// The process exit code of this failure.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) | Error::Diagnosed { unreadable: false } => 1,
            Error::StdoutClosed => 0,
            Error::Usage(_) => 2,
            Error::Io(_) | Error::Diagnosed { unreadable: true } => 3,
        }
    }

    /// The message to print, if one is still due.
    pub fn message(&self) -> Option<&str> {
        match self {
            Error::Input(m) | Error::Usage(m) | Error::Io(m) => Some(m),
            Error::Diagnosed { .. } | Error::StdoutClosed => None,
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message().unwrap_or("see the diagnostics above"))
    }
}

impl std::error::Error for Error {}

/// What the commands return.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A failure while writing `path`: exit 1 when the output names an input or another output
/// ([`crate::io::guard`]), else an I/O failure (exit 3).
pub fn writing(path: &std::path::Path, e: std::io::Error) -> Error {
    if let Some(r) = e
        .get_ref()
        .and_then(|r| r.downcast_ref::<crate::io::guard::Refused>())
    {
        return Error::Input(r.0.clone());
    }
    Error::Io(format!("writing {}: {e}", path.display()))
}

/// A command's result as the process ends it: the message on stderr and the exit code.
pub fn exit(result: Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(m) = e.message() {
                // Not eprintln!: it panics when stderr is closed too.
                use std::io::Write as _;
                let _ = writeln!(std::io::stderr(), "error: {m}");
            }
            ExitCode::from(e.exit_code())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes() {
        assert_eq!(Error::Input("x".into()).exit_code(), 1);
        assert_eq!(Error::Usage("x".into()).exit_code(), 2);
        assert_eq!(Error::Io("x".into()).exit_code(), 3);
        assert_eq!(Error::Diagnosed { unreadable: false }.exit_code(), 1);
        assert_eq!(Error::Diagnosed { unreadable: true }.exit_code(), 3);
        assert_eq!(Error::Diagnosed { unreadable: true }.message(), None);
        assert_eq!(Error::StdoutClosed.exit_code(), 0);
        assert_eq!(Error::StdoutClosed.message(), None);
    }
}
