//! `sagnac identify RECORDING --rate HZ [--spec SPEC --out SPEC2]`: noise terms (Q, N, B, K, R)
//! of a static recording by the runtime's identification (weighted NNLS on the overlapping
//! Allan variance at octave τ ≤ T/4, EDF weights from the fitted model's noise types), printed
//! in engineering units and optionally written into a spec.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use sagnac_compiler::emit::{self, NoiseFit as SpecNoise};
use sagnac_runtime::analysis::{self, Kind, NoiseFit, NoiseSpec, ONE_SIGMA, TauSet, Term, Theta};

use crate::allan::recording::{ColumnSel, ReadOptions, load_theta};
use crate::calibrate::{DEG, Failure, file_name, fmt4, load_spec, not_an_input};

#[derive(clap::Args)]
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
    /// Sample rate in Hz (default: from the t_s column).
    #[arg(long)]
    rate: Option<f64>,
    /// Column to analyse: a CSV header name or a 0-based index.
    #[arg(long)]
    column: Option<ColumnSel>,
    /// Multiply every sample by X first (e.g. to convert to deg/s).
    #[arg(long, default_value_t = 1.0)]
    scale: f64,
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

pub fn run(args: Args) -> u8 {
    match run_inner(&args) {
        Ok(()) => 0,
        Err((code, msg)) => {
            if !msg.is_empty() {
                eprintln!("error: {msg}");
            }
            code
        }
    }
}

/// The two-round identification `sagnac allan --fit` also uses: a first fit with EDFs from
/// lag-1 noise identification, then EDF weights from that fit's dominant noise types.
pub(crate) fn identify_theta(theta: &Theta, threads: usize) -> Result<NoiseFit, String> {
    let kind = Kind::Oadev;
    let n = theta.len_rate();
    let err = |e: analysis::AnalysisError| e.to_string();
    let ms = analysis::resolve_taus(&TauSet::Octave, n, theta.dt(), kind).map_err(err)?;
    let raw = analysis::deviations(theta, kind, &ms, threads).map_err(err)?;
    let auto = analysis::noise_alphas(theta, &raw, &NoiseSpec::Auto);
    let pts = analysis::finish_points(&raw, &auto, kind, n, ONE_SIGMA, false).map_err(err)?;
    let first = analysis::identify(&analysis::fit_points(&pts, n), kind).map_err(err)?;
    let alphas = analysis::noise_alphas(theta, &raw, &NoiseSpec::Model(Box::new(first)));
    let pts = analysis::finish_points(&raw, &alphas, kind, n, ONE_SIGMA, false).map_err(err)?;
    analysis::identify(&analysis::fit_points(&pts, n), kind).map_err(err)
}

/// Engineering units for a fit on deg/s data: (name, factor, unit).
const ENG: [(&str, f64, &str); 5] = [
    ("Q", 3600.0, "arcsec"),
    ("N", 60.0, "deg/sqrt(h)"),
    ("B", 3600.0, "deg/h"),
    ("K", 216_000.0, "deg/h/sqrt(h)"),
    ("R", 12_960_000.0, "deg/h^2"),
];

pub(crate) fn terms(f: &NoiseFit) -> [Term; 5] {
    [f.q, f.n, f.b, f.k, f.r]
}

/// Fixed-precision table (stable for snapshots).
pub(crate) fn report(header: &str, f: &NoiseFit) -> String {
    let mut s = format!(
        "# {header}\n# noise fit: {} octave points, tau {} .. {} s, weighted NNLS, reduced chi2 {:.2}\n",
        f.points,
        fmt4(f.tau_range.0),
        fmt4(f.tau_range.1),
        f.chi2_red
    );
    let _ = writeln!(
        s,
        "{:<4} {:>11} {:>11} {:>11} {:>11}  {:<14} status",
        "term", "value", "std_err", "ci95_lo", "ci95_hi", "unit"
    );
    for ((name, k, unit), t) in ENG.iter().zip(terms(f)) {
        let se = t.std_err.map_or_else(|| "-".to_string(), |v| fmt4(v * k));
        let status = if t.identified {
            "identified"
        } else {
            "not identified"
        };
        let _ = writeln!(
            s,
            "{name:<4} {:>11} {:>11} {:>11} {:>11}  {unit:<14} {status}",
            fmt4(t.value * k),
            se,
            fmt4(t.ci95.0 * k),
            fmt4(t.ci95.1 * k),
        );
    }
    let _ = writeln!(
        s,
        "curve minimum {} deg/h at tau {} s (B read as sigma_min/0.664: {} deg/h)",
        fmt4(f.min_dev * 3600.0),
        fmt4(f.min_tau),
        fmt4(f.b_from_min * 3600.0)
    );
    s
}

/// The fit (on deg/s data) as SI values for the spec: identified terms with their SE, the
/// others as 0 (absent).
pub(crate) fn spec_noise(f: &NoiseFit) -> SpecNoise {
    let si = 1.0 / DEG;
    let v = |t: Term| {
        if t.identified {
            Some((t.value * si, t.std_err.map(|e| e * si)))
        } else {
            Some((0.0, None))
        }
    };
    SpecNoise {
        quantization_rad: v(f.q),
        arw_rad_per_sqrt_s: v(f.n),
        bias_instability_rad_s: v(f.b),
        rrw_rad_per_s_sqrt_s: v(f.k),
        rate_ramp_rad_s2: v(f.r),
    }
}

/// Write the identified noise into `spec` → `out`.
pub(crate) fn write_spec(
    spec: &Path,
    src: &str,
    bi_is_map: bool,
    fit: &NoiseFit,
    out: &Path,
    source: &str,
) -> Result<(), Failure> {
    let note = format!("identified by sagnac identify from {source}");
    let edits = emit::noise_edits(&spec_noise(fit), bi_is_map, &note);
    let base = spec.parent().unwrap_or(Path::new(""));
    let text = emit::apply(&spec.display().to_string(), src, base, &edits).map_err(|e| (3, e))?;
    crate::atomic::write(out, text.as_bytes())
        .map_err(|e| (3, format!("writing {}: {e}", out.display())))
}

/// Is `model.noise.bias_instability` written as a mapping (`value:`, `window:` …) in `src`?
pub(crate) fn bi_is_map(src: &str) -> bool {
    let Ok(root) = sagnac_compiler::syntax::parse("spec", src) else {
        return false;
    };
    let get = |n: &sagnac_compiler::syntax::Node, key: &str| {
        n.as_map()
            .and_then(|m| m.iter().find(|(k, _)| k.key_text() == key))
            .map(|(_, v)| v.clone())
    };
    get(&root, "model")
        .and_then(|m| get(&m, "noise"))
        .and_then(|n| get(&n, "bias_instability"))
        .is_some_and(|b| b.as_map().is_some())
}

fn run_inner(args: &Args) -> Result<(), Failure> {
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
    let mut scale = args.scale;
    if args.volts {
        let Some((checked, _)) = &spec else {
            return Err((2, "--volts needs --spec".into()));
        };
        scale /= checked.ir.model().scale_factor_v_per_rad_s * (1.0 / DEG);
    }
    let rec = load_theta(
        &args.recording,
        &ReadOptions {
            column: args.column.clone(),
            rate: args.rate,
            scale,
        },
    )
    .map_err(|e| (e.exit_code(), e.to_string()))?;
    let shown = args.recording.display().to_string();
    let fit = identify_theta(&rec.theta, args.threads).map_err(|e| (1, format!("{shown}: {e}")))?;
    let header = format!(
        "{shown} [{}], {} samples at {} Hz, OADEV, input taken as deg/s",
        rec.column,
        rec.samples,
        fmt4(1.0 / rec.dt)
    );
    print!("{}", report(&header, &fit));
    if let (Some(out), Some((_, src)), Some(spec_path)) = (&args.out, &spec, &args.spec) {
        write_spec(
            spec_path,
            src,
            bi_is_map(src),
            &fit,
            out,
            &file_name(&args.recording),
        )?;
        println!("wrote {}", out.display());
    }
    Ok(())
}
