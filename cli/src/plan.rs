//! `sagnac plan SPEC --scene NAME`: what the scene needs of the model — each term's predicted
//! contribution, its fate (kept, folded, dropped) and why, and the predicted error of the
//! pruned model against the scene's budget.

use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The gyro spec (YAML).
    spec: PathBuf,
    /// The scene to plan (one of the spec's `scenes`); its `budget:` applies (defaults:
    /// 1 % ADEV, 0.01 deg/h in-run bias at 3σ).
    #[arg(long)]
    scene: String,
}

pub fn run(args: Args) -> u8 {
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let checked = match sagnac_compiler::compile_file(&args.spec) {
        Ok(c) => c,
        Err(d) => {
            eprint!("{}", d.render(color));
            let unreadable = d.len() == 1
                && d.iter()
                    .all(|d| d.message.starts_with("cannot read the spec file"));
            return if unreadable { 3 } else { 1 };
        }
    };
    if !checked.warnings.is_empty() {
        eprint!("{}", checked.warnings.render(color));
    }
    match sagnac_compiler::plan::plan_scene(&checked.ir, &args.scene) {
        None => {
            let names: Vec<&str> = checked.ir.scene_names().collect();
            eprintln!(
                "error: the spec has no scene `{}`; its scenes: {}",
                args.scene,
                if names.is_empty() {
                    "none".to_owned()
                } else {
                    names.join(", ")
                }
            );
            1
        }
        Some(Err(e)) => {
            eprintln!("error: cannot plan scene `{}`: {e}", args.scene);
            1
        }
        Some(Ok(plan)) => {
            print!("{plan}");
            0
        }
    }
}
