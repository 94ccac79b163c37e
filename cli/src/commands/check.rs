//! `sagnac check SPEC`: the diagnostics, or a summary of the checked model in engineering
//! units with the SI value beside each.

use std::path::PathBuf;

use crate::error::Result;
use crate::io::stdout;
use crate::spec;
use crate::summary::summary;

/// When to colour the diagnostics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Color {
    /// Colour when stderr is a terminal and NO_COLOR is unset.
    Auto,
    /// Always colour.
    Always,
    /// Never colour.
    Never,
}

impl Color {
    /// Whether to colour, `Auto` resolved.
    pub fn enabled(self) -> bool {
        match self {
            Color::Always => true,
            Color::Never => false,
            Color::Auto => spec::auto_color(),
        }
    }
}

const AFTER_HELP: &str = "\
What is checked: YAML structure and key names (with suggestions), units and dimensions,
signs, ranges, polynomial degrees (b_T, ΔS_T cubic in dT; b_Ṫ, ΔS_Ṫ linear in Tdot), the
scale-factor envelope (S > 0 and within ±10 % over the operating range and |Tdot| ≤ 10 K/min),
datasheet against model (warnings beyond 10 %), and every scene, CSV files included.

All problems are reported at once as file:line:col with the source line and a caret.

Exit status: 0 the spec is valid (warnings, if any, go to stderr); 1 it has errors;
3 it cannot be read.

On success the checked model is summarised on stdout in engineering units, each value
followed by its SI value: `ARW N  0.04 deg/√h (1.1636e-5 rad/√s)`.

Examples:
  sagnac check spec/vg910q.yaml
  sagnac check --ir spec/full.yaml     # the IR as the compiler sees it (all SI)
  sagnac check -q spec/minimal.yaml    # diagnostics only";

/// `sagnac check`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = AFTER_HELP)]
pub struct Args {
    /// The spec file (YAML), e.g. spec/vg910q.yaml. CSV paths inside it are relative to it.
    pub spec: PathBuf,
    /// Print the checked IR (every value in SI with its source text) instead of the summary.
    #[arg(long)]
    pub ir: bool,
    /// Print only the diagnostics, no summary.
    #[arg(long, short)]
    pub quiet: bool,
    /// Colour the diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    pub color: Color,
}

/// Check the spec; print the summary, the IR or nothing.
pub fn run(args: Args) -> Result<()> {
    let checked = spec::compile(&args.spec, args.color.enabled())?;
    if args.ir {
        stdout::print(&checked.ir.to_string())
    } else if !args.quiet {
        stdout::print(&summary(&checked.ir))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::parse;

    #[test]
    fn arguments() {
        let a = parse::<Args>(&["check", "-q", "--color", "never", "s.yaml"]);
        assert!(a.quiet && !a.ir);
        assert_eq!(a.color, Color::Never);
        assert!(!a.color.enabled());
        assert_eq!(a.spec, PathBuf::from("s.yaml"));
    }
}
