//! The commands' reports on stdout. A reader that closes the pipe early (`sagnac … | head`)
//! ends the command quietly with exit 0 ([`Error::StdoutClosed`]), never a panic: `print!`
//! panics on a broken pipe, so the commands print through [`print`].

use std::io::{ErrorKind, Write as _};

use crate::error::{Error, Result};

/// Write `text` to stdout and flush it; a closed pipe is [`Error::StdoutClosed`].
pub fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| {
            if e.kind() == ErrorKind::BrokenPipe {
                Error::StdoutClosed
            } else {
                Error::Io(format!("writing stdout: {e}"))
            }
        })
}
