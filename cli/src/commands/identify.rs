//! `sagnac identify RECORDING --rate HZ [--spec SPEC --out SPEC2]`: noise terms (Q, N, B, K, R)
//! of a static recording by the runtime's identification (weighted NNLS on the overlapping
//! Allan variance at octave τ ≤ T/4, EDF weights from the fitted model's noise types), printed
//! in engineering units and optionally written into a spec.

use std::path::{Path, PathBuf};

use sagnac_compiler::emit;
use sagnac_compiler::writeback::from_analysis::{bi_is_map, spec_noise};
use sagnac_runtime::analysis::NoiseFit;

use crate::args::{DEG, SampledColumn};
use crate::error::{Error, Result, writing};
use crate::io::recording::{ReadOptions, load_theta};
use crate::io::{atomic, stdout};
use crate::number::fmt4;
use crate::spec::{file_name, load_spec, not_an_input};
use crate::steps::noise::{identify_theta, report};

/// `sagnac identify`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Input: the rate column in deg/s (after --scale), or the output in volts with --volts \
(converted with the spec's datasheet scale factor). CSV with a header or one number per line, \
or .npy; see `sagnac allan --help` for the formats.

With --spec and --out, the identified terms replace the spec's noise section (terms that are \
not identified are written as 0, with their upper bound in the note) and their standard errors \
go to `model.noise.std_err`; everything else in the file is kept.

Exit codes: 0 ok, 1 bad input, 2 usage, 3 I/O failure.")]
pub struct Args {
    /// Static recording: .csv or .npy.
    recording: PathBuf,
    #[command(flatten)]
    sampled: SampledColumn,
    /// The column is the gyro output in volts: divide by the spec's scale factor.
    #[arg(long, requires = "spec")]
    volts: bool,
    /// Spec to write the identified noise into (with --out).
    #[arg(long)]
    spec: Option<PathBuf>,
    /// Write the spec with the identified noise here.
    #[arg(long, requires = "spec")]
    out: Option<PathBuf>,
    /// Worker threads (0 = all cores); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

/// Write the identified noise into `spec` → `out`.
fn write_spec(spec: &Path, src: &str, fit: &NoiseFit, out: &Path, source: &str) -> Result<()> {
    let note = format!("identified by sagnac identify from {source}");
    let edits = emit::noise_edits(&spec_noise(fit), bi_is_map(src), &note);
    let base = spec.parent().unwrap_or(Path::new(""));
    let shown = spec.display().to_string();
    let text = emit::apply(&shown, src, base, &edits).map_err(Error::Io)?;
    // Relative CSV paths must still find their files from where the spec is written.
    let out_dir = out.parent().unwrap_or(Path::new(""));
    let text = emit::rebase_files(&shown, &text, base, out_dir).map_err(Error::Io)?;
    atomic::write(out, text.as_bytes()).map_err(|e| writing(out, e))
}

/// The `--scale` to apply: with `--volts`, divided by the spec's scale factor in V/(deg/s).
fn effective_scale(args: &Args, s0_v_per_rad_s: Option<f64>) -> Result<f64> {
    if !args.volts {
        return Ok(args.sampled.scale);
    }
    let s0 = s0_v_per_rad_s.ok_or_else(|| Error::Usage("--volts needs --spec".into()))?;
    Ok(args.sampled.scale / (s0 * (1.0 / DEG)))
}

/// Identify the recording's noise; print it, and write it into a spec with `--out`.
pub fn run(args: Args) -> Result<()> {
    if let Some(out) = &args.out {
        let mut inputs: Vec<&Path> = vec![&args.recording];
        if let Some(s) = &args.spec {
            inputs.push(s);
        }
        not_an_input(out, &inputs)?;
    }
    let spec = match &args.spec {
        Some(p) => Some(load_spec(p)?),
        None => None,
    };
    let s0 = spec
        .as_ref()
        .map(|(c, _)| c.ir.model().scale_factor_v_per_rad_s);
    let rec = load_theta(
        &args.recording,
        &ReadOptions {
            column: args.sampled.column.clone(),
            rate: args.sampled.rate,
            scale: effective_scale(&args, s0)?,
            gaps: args.sampled.gaps,
        },
    )?;
    let shown = args.recording.display().to_string();
    let fit = identify_theta(&rec.theta, args.threads)
        .map_err(|e| Error::Input(format!("{shown}: {e}")))?;
    let header = format!(
        "{shown} [{}], {} samples at {} Hz, OADEV, input taken as deg/s",
        rec.column,
        rec.samples,
        fmt4(1.0 / rec.dt)
    );
    stdout::print(&report(&header, &fit))?;
    if let (Some(out), Some((_, src)), Some(spec_path)) = (&args.out, &spec, &args.spec) {
        write_spec(spec_path, src, &fit, out, &file_name(&args.recording))?;
        stdout::print(&format!("wrote {}\n", out.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{parse, try_parse};

    #[test]
    fn volts_divide_by_the_scale_factor() {
        let a = parse::<Args>(&["identify", "r.csv", "--rate", "100"]);
        assert_eq!(a.sampled.rate, Some(100.0));
        assert_eq!(effective_scale(&a, None).unwrap(), 1.0);
        let v = parse::<Args>(&["identify", "r.csv", "--volts", "--spec", "s.yaml"]);
        let s0 = 0.007 * DEG; // 7 mV/(deg/s) in V/(rad/s)
        assert!((effective_scale(&v, Some(s0)).unwrap() - 1.0 / 0.007).abs() < 1e-9);
        assert_eq!(effective_scale(&v, None).unwrap_err().exit_code(), 2);
        assert!(try_parse::<Args>(&["identify", "r.csv", "--volts"]).is_err());
    }
}
