//! Helpers of the unit tests.

use clap::{Args, FromArgMatches};

/// Parse a command's arguments (`argv[0]` is the command name).
pub fn try_parse<A: Args + FromArgMatches>(argv: &[&str]) -> Result<A, clap::Error> {
    let cmd = A::augment_args(clap::Command::new("test"));
    let m = cmd.try_get_matches_from(argv)?;
    A::from_arg_matches(&m)
}

/// Like [`try_parse`], for arguments that must parse.
pub fn parse<A: Args + FromArgMatches>(argv: &[&str]) -> A {
    try_parse(argv).unwrap_or_else(|e| panic!("{e}"))
}

/// A deterministic white rate in [−0.5, 0.5) (an LCG: no randomness crate in the tests).
pub fn white(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect()
}

/// A spec of the repository, by file name.
pub fn repo_spec(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../spec")
        .join(name)
}
