//! An IMU spec's `sim`, `calibrate` and `compensate`: the scene's six channels to a file, the
//! triads' fit from such a recording against the same scene (the known rate and specific
//! force of each dwell come from the scene, not from the file), and the compensated ω′ and f′
//! of every sample of such a recording.
//!
//! A recording holds `t_s`, the six channel outputs named by axis (`gyro_x` … `accel_z`, in
//! the units of each channel's output chain) and `temp_c`, the IMU's one temperature sensor
//! (the x gyro's temperature; every channel is compensated at it).

use std::fmt::Write as _;
use std::io::{BufWriter, Write};
use std::path::Path;

use sagnac_compiler::Ir;
use sagnac_compiler::emit;
use sagnac_compiler::writeback::imu::{triad_cal, triad_edits};
use sagnac_runtime::calibrate::CalibError;
use sagnac_runtime::compensator::Flags;
use sagnac_runtime::imu::calibrate::{self, Dwell, ImuCalibration, Options, TriadFit};
use sagnac_runtime::imu::run::{ImuSample, ImuSceneSim};
use sagnac_runtime::imu::scene::ImuScene;
use sagnac_runtime::imu::{ImuModel, Triad};
use sagnac_runtime::kernel::imu::{ImuCompensator, ImuEstimate};
use sagnac_runtime::kernel::triad::{TriadTerms, Vec3};
use sagnac_runtime::model::profile::Rate;

use crate::args::{C0, DEG, DEG_H};
use crate::error::{Error, Result, writing};
use crate::io::columns::{Columns, load_columns};
use crate::io::recording::ColumnSel;
use crate::io::{atomic, stdout};
use crate::number::fmt4;
use crate::spec::file_name;

const G: f64 = sagnac_runtime::imu::scene::STANDARD_GRAVITY;

/// The recording's column names: time, the six channels, the temperature.
pub fn columns(axes: &[String; 3]) -> Vec<String> {
    let mut c = vec![String::from("t_s")];
    for kind in ["gyro", "accel"] {
        c.extend(axes.iter().map(|a| format!("{kind}_{a}")));
    }
    c.push("temp_c".into());
    c
}

fn imu_model(ir: &Ir, spec: &Path) -> Result<ImuModel> {
    let model = ir
        .imu_model()
        .ok_or_else(|| Error::Input(format!("{}: not an IMU spec", spec.display())))?;
    if model.accel.is_none() {
        return Err(Error::Input(format!(
            "{}: the IMU has no accelerometers; `sim`, `calibrate` and `compensate` need both \
             triads",
            spec.display()
        )));
    }
    Ok(model)
}

fn model_and_scene(ir: &Ir, scene: &str, spec: &Path) -> Result<(ImuModel, ImuScene)> {
    let model = imu_model(ir, spec)?;
    let scene = ir
        .imu_scene(scene)
        .ok_or_else(|| crate::spec::no_scene(scene, spec, ir))?;
    Ok((model, scene))
}

fn row(s: &ImuSample) -> [f64; 8] {
    let a = s.output.accel.expect("checked: the IMU has accelerometers");
    let g = &s.output.gyro;
    [
        s.t_s,
        g[0].u_v,
        g[1].u_v,
        g[2].u_v,
        a[0].u_v,
        a[1].u_v,
        a[2].u_v,
        g[0].temp_gyro_k - C0,
    ]
}

/// Write `rows` under `names` into `out` (.npy when `npy`, else CSV), atomically.
fn write_table<const N: usize>(
    out: &Path,
    names: &[String],
    npy: bool,
    len: u64,
    rows: impl Iterator<Item = [f64; N]>,
) -> Result<()> {
    atomic::write_with(out, |f| {
        let mut w = BufWriter::new(f);
        if npy {
            use npyz::WriterBuilder;
            let mut n = npyz::WriteOptions::new()
                .default_dtype()
                .shape(&[len, N as u64])
                .writer(&mut w)
                .begin_nd()?;
            for r in rows {
                r.iter().try_for_each(|v| n.push(v))?;
            }
            n.finish()?;
        } else {
            writeln!(w, "{}", names.join(","))?;
            for r in rows {
                writeln!(w, "{}", r.map(|v| v.to_string()).join(","))?;
            }
        }
        w.flush()
    })
    .map_err(|e| writing(out, e))
}

/// Simulate `scene` of an IMU spec into `out` (.npy when `npy`, else CSV), atomically.
pub fn simulate(
    ir: &Ir,
    spec: &Path,
    scene: &str,
    seed: Option<u64>,
    out: &Path,
    npy: bool,
) -> Result<()> {
    let (model, scene) = model_and_scene(ir, scene, spec)?;
    let sim = ImuSceneSim::new(&model, &scene, seed)
        .map_err(|e| Error::Input(format!("cannot simulate: {e}")))?;
    let names = columns(&model.axes);
    let len = sim.len();
    write_table(out, &names, npy, len, sim.map(|s| row(&s)))
}

/// The recording's time and six channels and temperature (`cols[0..6]`, `cols[6]` in °C),
/// by name from a CSV, by position from a .npy.
fn load_recording(model: &ImuModel, recording: &Path) -> Result<Columns> {
    let names = columns(&model.axes);
    // A .npy has no names: its columns are in the order `sim` writes them.
    let npy = crate::io::recording::is_npy(recording);
    let sel: Vec<ColumnSel> = (names.iter().enumerate())
        .map(|(i, n)| match npy {
            true => ColumnSel::Index(i),
            false => ColumnSel::Name(n.clone()),
        })
        .collect();
    let wanted: Vec<(&str, &ColumnSel)> = names[1..]
        .iter()
        .map(String::as_str)
        .zip(&sel[1..])
        .collect();
    load_columns(recording, &sel[0], &wanted)
}

/// Sample `k` through the compensator: the recording's one temperature for every channel.
fn compensate_row(comp: &mut ImuCompensator, data: &Columns, k: usize) -> ImuEstimate {
    let c = |i: usize| data.cols[i][k];
    let temp = [c(6) + C0; 3];
    comp.compensate(&[c(0), c(1), c(2)], &temp, &[c(3), c(4), c(5)], &temp)
}

/// The compensated recording's column names: time, ω′ per axis (deg/s), f′ per axis (m/s²),
/// the flags.
pub fn compensated_columns(axes: &[String; 3]) -> Vec<String> {
    let mut c = vec![String::from("t_s")];
    c.extend(axes.iter().map(|a| format!("rate_{a}_dps")));
    c.extend(axes.iter().map(|a| format!("f_{a}_m_s2")));
    c.push("flags".into());
    c
}

/// The six channels' flags in one number: channel c's four bits at bit 4c.
fn packed(flags: &[Flags; 6]) -> u32 {
    (flags.iter().enumerate()).fold(0, |p, (c, f)| p | u32::from(f.0) << (4 * c))
}

/// Compensate an IMU recording (what `sim` writes) into `out` (.npy when `npy`, else CSV),
/// atomically, by the runtime's IMU compensator; print how many samples each channel flagged.
pub fn compensate(ir: &Ir, spec: &Path, recording: &Path, out: &Path, npy: bool) -> Result<()> {
    let model = imu_model(ir, spec)?;
    let data = load_recording(&model, recording)?;
    let mut comp = model
        .compensator(data.dt)
        .map_err(|e| Error::Input(format!("cannot build the compensator: {e}")))?;
    let mut flagged = [0usize; 6];
    let rows = (0..data.t.len()).map(|k| {
        let e = compensate_row(&mut comp, &data, k);
        for (n, f) in flagged.iter_mut().zip(&e.flags) {
            *n += usize::from(!f.is_empty());
        }
        let (w, f) = (e.rate_rad_s, e.specific_force_m_s2);
        let p = f64::from(packed(&e.flags));
        [
            data.t[k],
            w[0] * DEG,
            w[1] * DEG,
            w[2] * DEG,
            f[0],
            f[1],
            f[2],
            p,
        ]
    });
    let names = compensated_columns(&model.axes);
    write_table(out, &names, npy, data.t.len() as u64, rows)?;
    let mut s = format!(
        "# compensated {} IMU samples at {} Hz; samples flagged per channel:",
        data.t.len(),
        fmt4(1.0 / data.dt)
    );
    for (name, n) in columns(&model.axes)[1..7].iter().zip(flagged) {
        let _ = write!(s, " {name} {n}");
    }
    let _ = writeln!(s, "\nwrote {}", out.display());
    stdout::print(&s)
}

/// Each dwell of `scene` from the recording: mean indicated outputs (single-axis
/// compensation only, the axis terms left in) and mean true inputs, samples within `settle_s`
/// of a dwell's start left out.
fn dwells(
    model: &ImuModel,
    scene: &ImuScene,
    recording: &Path,
    settle_s: f64,
) -> Result<Vec<Dwell>> {
    let data = load_recording(model, recording)?;
    let ideal = |t: &Triad| Triad {
        terms: TriadTerms::IDEAL,
        ..t.clone()
    };
    let bare = ImuModel {
        gyro: ideal(&model.gyro),
        accel: model.accel.as_ref().map(ideal),
        ..model.clone()
    };
    let mut comp = bare
        .compensator(data.dt)
        .map_err(|e| Error::Input(format!("cannot compensate: {e}")))?;
    let end = scene.scene.duration_s;
    if let Some(&last) = data.t.last().filter(|&&t| t >= end) {
        return Err(Error::Input(format!(
            "{}: the recording runs to {last} s, past the end of scene `{}` ({end} s); is it \
             a recording of another scene?",
            recording.display(),
            scene.scene.name
        )));
    }
    let segs = &scene.segments;
    let mut rate = Rate::new(&scene.scene.rate);
    // Per dwell: sample count, Σ gyro, Σ accel, Σ ω, Σ f.
    let mut sums = vec![(0usize, [[0.0; 3]; 4]); segs.len()];
    let mut seg = 0;
    for (k, &t) in data.t.iter().enumerate() {
        while seg + 1 < segs.len() && segs[seg + 1].start_s <= t {
            seg += 1;
        }
        let e = compensate_row(&mut comp, &data, k);
        if t < segs[seg].start_s + settle_s {
            continue;
        }
        let inputs = scene.inputs(seg, t, rate.at(t));
        let (n, s) = &mut sums[seg];
        *n += 1;
        let add = [
            e.rate_rad_s,
            e.specific_force_m_s2,
            inputs.rate_rad_s,
            inputs.specific_force_m_s2,
        ];
        for (acc, v) in s.iter_mut().zip(add) {
            acc.iter_mut().zip(v).for_each(|(a, x)| *a += x);
        }
    }
    let empty: Vec<String> = sums
        .iter()
        .enumerate()
        .filter(|(_, (n, _))| *n < 2)
        .map(|(i, _)| format!("{} (from {} s)", i + 1, segs[i].start_s))
        .collect();
    if !empty.is_empty() {
        return Err(Error::Input(format!(
            "{}: the recording has fewer than 2 samples (after --settle) in dwell(s) {} of \
             scene `{}`; record the whole scene ({} s)",
            recording.display(),
            empty.join(", "),
            scene.scene.name,
            scene.scene.duration_s
        )));
    }
    Ok(sums
        .iter()
        .map(|(n, s)| {
            let m = |v: &Vec3| v.map(|x| x / *n as f64);
            Dwell {
                gyro: m(&s[0]),
                accel: m(&s[1]),
                rate_rad_s: m(&s[2]),
                specific_force_m_s2: m(&s[3]),
            }
        })
        .collect())
}

/// The fit as a table: estimate ± 1σ per term, in the spec's units.
fn report(shown: &str, axes: &[String; 3], cal: &ImuCalibration) -> String {
    let mut o = format!(
        "IMU calibration of {shown} ({} dof per axis)\n",
        cal.gyro.dof
    );
    let mut block = |title: &str, f: &TriadFit, bias: (&str, f64), g: bool| {
        let _ = writeln!(o, "{title}");
        for i in 0..3 {
            let pm = |v: f64, s: f64, k: f64| format!("{:.4} ± {:.4}", v * k, s * k);
            let (t, s) = (&f.terms, &f.std_err);
            let _ = writeln!(
                o,
                "  {:<2} scale factor {} ppm, bias {} {}",
                axes[i],
                pm(t.sensitivity[i][i] - 1.0, s.sensitivity[i][i], 1e6),
                pm(t.bias[i], s.bias[i], bias.1),
                bias.0
            );
            for j in (0..3).filter(|&j| j != i) {
                let _ = write!(
                    o,
                    "     {}{}: misalignment {} mrad",
                    axes[i],
                    axes[j],
                    pm(t.sensitivity[i][j], s.sensitivity[i][j], 1e3)
                );
                if g {
                    let _ = write!(
                        o,
                        ", g-sensitivity {} deg/h/g",
                        pm(t.g[i][j], s.g[i][j], DEG_H * G)
                    );
                }
                o.push('\n');
            }
            if g {
                let _ = writeln!(
                    o,
                    "     {0}{0}: g-sensitivity {1} deg/h/g",
                    axes[i],
                    pm(t.g[i][i], s.g[i][i], DEG_H * G)
                );
            }
        }
    };
    block("gyros", &cal.gyro, ("deg/h", DEG_H), true);
    block("accelerometers", &cal.accel, ("mg", 1e3 / G), false);
    o
}

/// What `calibrate` on an IMU spec needs.
pub struct CalibrateIn<'a> {
    pub spec: &'a Path,
    pub src: &'a str,
    pub ir: &'a Ir,
    pub recording: &'a Path,
    /// `None`: the spec's one scene with a built-in profile.
    pub scene: Option<&'a str>,
    pub out: Option<&'a Path>,
    pub settle_s: f64,
}

fn default_scene<'a>(ir: &'a Ir, spec: &Path) -> Result<&'a str> {
    let with: Vec<&str> = ir
        .scenes
        .iter()
        .filter(|s| s.motion.as_ref().is_some_and(|m| m.profile.is_some()))
        .map(|s| s.name.as_str())
        .collect();
    match with.as_slice() {
        [one] => Ok(one),
        _ => Err(Error::Usage(format!(
            "{}: name the recorded scene with --scene (the spec has {} scene(s) with a built-in \
             profile)",
            spec.display(),
            with.len()
        ))),
    }
}

/// Fit both triads; print the report, write the spec with the fit and its `std_err` with `out`.
pub fn calibrate(c: CalibrateIn) -> Result<()> {
    let scene = match c.scene {
        Some(s) => s,
        None => default_scene(c.ir, c.spec)?,
    };
    let (model, scene) = model_and_scene(c.ir, scene, c.spec)?;
    let shown = c.recording.display().to_string();
    let dwells = dwells(&model, &scene, c.recording, c.settle_s)?;
    let cal = calibrate::calibrate(&dwells, Options::default()).map_err(|e| match e {
        CalibError::Input(m) | CalibError::Inseparable { message: m, .. } => {
            Error::Input(format!("{shown}: {m}"))
        }
    })?;
    stdout::print(&report(&shown, &model.axes, &cal))?;
    let Some(out) = c.out else {
        return Ok(());
    };
    let note = format!("fitted by sagnac calibrate from {}", file_name(c.recording));
    let (g, gs) = triad_cal(&cal.gyro, true);
    let (a, as_) = triad_cal(&cal.accel, false);
    let mut edits = triad_edits("gyro", &g, &gs, &note);
    edits.extend(triad_edits("accel", &a, &as_, &note));
    let base = c.spec.parent().unwrap_or(Path::new(""));
    let spec_name = c.spec.display().to_string();
    let text = emit::apply(&spec_name, c.src, base, &edits)
        .map_err(|e| Error::Input(format!("{shown}: the fitted triads do not check: {e}")))?;
    let out_dir = out.parent().unwrap_or(Path::new(""));
    let text = emit::rebase_files(&spec_name, &text, base, out_dir).map_err(Error::Io)?;
    atomic::write(out, text.as_bytes()).map_err(|e| writing(out, e))?;
    stdout::print(&format!("wrote {}\n", out.display()))
}
