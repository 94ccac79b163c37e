//! `sagnac compensate SPEC RECORDING --out RATE`: the compensated rate
//! `ω′ = (u − S0·b′(T,Ṫ)) / S′(T,Ṫ)` (paper eq. 3 with eq. 7–8) of every sample, with the
//! compensator's per-sample flags, by the runtime's compensator (the same arithmetic the
//! generated `no_std` compensator runs, with its causal Ṫ estimator).

use std::fmt::Write as _;
use std::path::PathBuf;

use sagnac_runtime::compensator::{Compensator, CompensatorParams, Flags};
use sagnac_runtime::model::GyroModel;
use sagnac_runtime::tdot::TdotConfig;
use sagnac_runtime::thermal::ThermalCoeffs;

use crate::allan::recording::ColumnSel;
use crate::calibrate::{
    DEG, DEG_H, Failure, TempUnit, fmt4, load_columns, load_spec, not_an_input,
};

#[derive(clap::Args)]
#[command(after_help = "\
Output: CSV `t_s,rate_dps,flags` or .npy (rows of the same three values). `flags` is a bit set: \
1 temperature outside the calibrated range (clamped), 2 output at the range limit (saturated, \
not trusted), 4 scale-factor guard (S'/S0 outside 1 ± 5 %), 8 Ṫ estimator still warming up \
(the first --tdot-window seconds; Ṫ = 0 used).

With --rate-column (the table rate, deg/s) the summary also compares the uncompensated u/S0 and \
the compensated rate with the truth.

Exit codes: 0 ok, 1 bad input, 2 usage, 3 I/O failure.")]
pub struct Args {
    /// The (calibrated) gyro spec.
    spec: PathBuf,
    /// The recording (.csv or .npy).
    recording: PathBuf,
    /// Output file, .csv or .npy.
    #[arg(long)]
    out: PathBuf,
    /// Time column (s).
    #[arg(long, default_value = "t_s")]
    time: ColumnSel,
    /// Gyro output column (V).
    #[arg(long, default_value = "u_v")]
    output: ColumnSel,
    /// Gyro temperature column.
    #[arg(long, default_value = "temp_gyro_c")]
    temperature: ColumnSel,
    /// Unit of the temperature column.
    #[arg(long, value_enum, default_value_t = TempUnit::DegC)]
    temp_unit: TempUnit,
    /// True-rate column (deg/s) for an error summary, e.g. rate_true_dps.
    #[arg(long)]
    rate_column: Option<ColumnSel>,
    /// Length of the causal Ṫ regression window, s (block means of 1 s; at most 256).
    #[arg(long, default_value_t = 120)]
    tdot_window: usize,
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

/// The compensator of `model` (guard ε = 5 %, causal Ṫ over `window_s` 1 s blocks).
pub(crate) fn compensator(
    model: &GyroModel,
    dt: f64,
    window_s: usize,
) -> Result<Compensator, String> {
    let s0 = model.scale_factor_v_per_rad_s;
    let thermal = model.thermal.as_ref().map(|th| {
        (
            ThermalCoeffs::new(th.t_ref_k, th.bias_t, th.bias_tdot, th.sf_t, th.sf_tdot),
            th.calibrated_k,
        )
    });
    Compensator::new(
        CompensatorParams {
            s0,
            u_max: s0.abs() * model.range_rad_s,
            thermal,
            sf_guard: 0.05,
            tdot: TdotConfig {
                block_s: 1.0,
                window_blocks: window_s,
            },
        },
        dt,
    )
    .map_err(|e| format!("cannot build the compensator: {e}"))
}

/// Compensated rates (rad/s) and flags of a whole recording.
pub(crate) fn compensate_all(
    comp: &mut Compensator,
    u: &[f64],
    temp_k: &[f64],
) -> (Vec<f64>, Vec<Flags>) {
    u.iter()
        .zip(temp_k)
        .map(|(&u, &t)| {
            let e = comp.compensate(u, t);
            (e.rate_rad_s, e.flags)
        })
        .unzip()
}

/// RMS of the `block`-sample means of `x` over samples where `ok` holds (partial blocks and
/// flagged samples skipped), and the overall mean.
pub(crate) fn block_stats(x: &[f64], ok: &[bool], block: usize) -> (f64, f64, usize) {
    let (mut sum, mut k, mut sq, mut nb, mut all, mut nall) = (0.0, 0, 0.0, 0usize, 0.0, 0usize);
    for (v, &g) in x.iter().zip(ok) {
        if !g {
            continue;
        }
        all += v;
        nall += 1;
        sum += v;
        k += 1;
        if k == block {
            let m = sum / block as f64;
            sq += m * m;
            nb += 1;
            (sum, k) = (0.0, 0);
        }
    }
    let rms = if nb > 0 {
        (sq / nb as f64).sqrt()
    } else {
        f64::NAN
    };
    let mean = if nall > 0 {
        all / nall as f64
    } else {
        f64::NAN
    };
    (rms, mean, nb)
}

fn run_inner(args: &Args) -> Result<(), Failure> {
    not_an_input(&args.out, &[&args.spec, &args.recording])?;
    let ext = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let npy = match ext.as_deref() {
        Some("csv") => false,
        Some("npy") => true,
        _ => {
            return Err((
                2,
                format!(
                    "--out {}: the file name must end in .csv or .npy",
                    args.out.display()
                ),
            ));
        }
    };
    let (checked, _) = load_spec(&args.spec)?;
    let model = checked.ir.model();
    let mut wanted: Vec<(&str, &ColumnSel)> =
        vec![("output", &args.output), ("temperature", &args.temperature)];
    if let Some(r) = &args.rate_column {
        wanted.push(("rate", r));
    }
    let data = load_columns(&args.recording, &args.time, &wanted)?;
    let temp: Vec<f64> = data.cols[1]
        .iter()
        .map(|v| args.temp_unit.to_k(*v))
        .collect();
    let mut comp = compensator(&model, data.dt, args.tdot_window).map_err(|e| (1, e))?;
    let (rate, flags) = compensate_all(&mut comp, &data.cols[0], &temp);

    let bytes = if npy {
        npy_bytes(&data.t, &rate, &flags).map_err(|e| (3, format!("encoding .npy: {e}")))?
    } else {
        let mut s = String::with_capacity(rate.len() * 40);
        s.push_str("t_s,rate_dps,flags\n");
        for ((t, w), f) in data.t.iter().zip(&rate).zip(&flags) {
            let _ = writeln!(s, "{t},{},{}", w * DEG, f.0);
        }
        s.into_bytes()
    };
    crate::atomic::write(&args.out, &bytes)
        .map_err(|e| (3, format!("writing {}: {e}", args.out.display())))?;

    print!("{}", summary(&model, &data, &rate, &flags));
    println!("wrote {}", args.out.display());
    Ok(())
}

fn npy_bytes(t: &[f64], rate: &[f64], flags: &[Flags]) -> std::io::Result<Vec<u8>> {
    use npyz::WriterBuilder;
    let mut buf = Vec::new();
    {
        let mut w = npyz::WriteOptions::new()
            .default_dtype()
            .shape(&[t.len() as u64, 3])
            .writer(&mut buf)
            .begin_nd()?;
        for ((t, r), f) in t.iter().zip(rate).zip(flags) {
            w.push(t)?;
            w.push(&(r * DEG))?;
            w.push(&f64::from(f.0))?;
        }
        w.finish()?;
    }
    Ok(buf)
}

fn summary(
    model: &GyroModel,
    data: &crate::calibrate::Columns,
    rate: &[f64],
    flags: &[Flags],
) -> String {
    let n = rate.len();
    let count = |f: Flags| flags.iter().filter(|x| x.contains(f)).count();
    let mut s = format!(
        "# compensated {n} samples at {} Hz; flagged: {} out of range, {} saturated, {} SF guard, {} Tdot warm-up\n",
        fmt4(1.0 / data.dt),
        count(Flags::OUT_OF_RANGE),
        count(Flags::SATURATED),
        count(Flags::SF_GUARD),
        count(Flags::TDOT_WARMUP),
    );
    if model.thermal.is_none() {
        s.push_str("the spec has no thermal model: rate = u/S0\n");
    }
    if let Some(truth) = data.cols.get(2) {
        let s0 = model.scale_factor_v_per_rad_s;
        let ok: Vec<bool> = flags.iter().map(|f| f.is_empty()).collect();
        let block = ((100.0 / data.dt).round() as usize).max(1);
        let raw_err: Vec<f64> = data.cols[0]
            .iter()
            .zip(truth)
            .map(|(u, w)| u / s0 - w / DEG)
            .collect();
        let comp_err: Vec<f64> = rate.iter().zip(truth).map(|(r, w)| r - w / DEG).collect();
        let (r_raw, m_raw, nb) = block_stats(&raw_err, &ok, block);
        let (r_comp, m_comp, _) = block_stats(&comp_err, &ok, block);
        let _ = writeln!(
            s,
            "error vs the true rate over {nb} unflagged 100 s blocks: uncompensated u/S0 mean {} deg/h, rms {} deg/h; compensated mean {} deg/h, rms {} deg/h",
            fmt4(m_raw * DEG_H),
            fmt4(r_raw * DEG_H),
            fmt4(m_comp * DEG_H),
            fmt4(r_comp * DEG_H)
        );
    }
    s
}
