//! `sagnac plan SPEC --scene NAME`: what the scene needs of the model — each term's predicted
//! contribution, its fate (kept, folded, dropped) and why, and the predicted error of the
//! pruned model against the scene's budget.

use std::path::PathBuf;

use crate::error::{Error, Result};
use crate::spec;

/// `sagnac plan`'s arguments.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The gyro spec (YAML).
    spec: PathBuf,
    /// The scene to plan (one of the spec's `scenes`); its `budget:` applies (defaults:
    /// 1 % ADEV, 0.01 deg/h in-run bias at 3σ).
    #[arg(long)]
    scene: String,
}

/// The plan of one scene, printed.
pub fn run(args: Args) -> Result<()> {
    let checked = spec::compile(&args.spec, spec::auto_color())?;
    match sagnac_compiler::plan::plan_scene(&checked.ir, &args.scene) {
        None => Err(spec::no_scene(&args.scene, &args.spec, &checked.ir)),
        Some(Err(e)) => Err(Error::Input(format!(
            "cannot plan scene `{}`: {e}",
            args.scene
        ))),
        Some(Ok(plan)) => crate::io::stdout::print(&plan.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{parse, repo_spec};

    #[test]
    fn unknown_scenes_are_input_errors() {
        let spec = repo_spec("vg910q.yaml");
        let mut a = parse::<Args>(&["plan", "x.yaml", "--scene", "nowhere"]);
        a.spec = spec;
        let e = run(a).unwrap_err();
        assert_eq!(e.exit_code(), 1);
        let m = e.message().unwrap();
        assert!(m.starts_with("no scene `nowhere` in "), "{m}");
        assert!(m.contains("(scenes: static_day, "), "{m}");
    }
}
