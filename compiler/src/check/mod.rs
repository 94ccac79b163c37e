//! The checker: YAML tree → IR, reporting every problem at once (sorted by position).
//!
//! Structure: `reader` walks mappings (unknown/missing keys), `value` turns scalars into
//! checked SI quantities, `scenes`/`csv` read the scenes, `rules` runs the cross-checks that
//! need the whole model (scale-factor excursion, datasheet vs model, sampling vs bandwidth).

mod csv;
mod datasheet;
#[cfg(test)]
mod datasheet_tests;
mod imu;
mod imu_terms;
mod motion;
mod output;
mod reader;
mod rules;
mod runs;
mod scenes;
mod spread;
mod value;

use std::path::Path;

use crate::diag::Diagnostics;
use crate::front::expr::Var::{DT, Tdot};
use crate::front::syntax::{self, Kind, Node};
use crate::ir::{
    BiasInstability, Datasheet, GaussMarkov, Interval, Ir, Model, Noise, Output, Poly, Quantity,
    Thermal, TurnOn,
};
use datasheet::TEMPERATURE_RANGE;
use datasheet::{ARW, check_datasheet};
use reader::{Ctx, Fields};
use value::Coef::{Bias, ScaleFactor};
use value::{Expect, PolyExpect, Sign, interval, poly, quantity};

pub use scenes::MAX_BREAKPOINTS;

/// The format version this compiler reads.
pub const FORMAT_VERSION: u32 = 1;

/// Check a spec's text. `file` names it in messages; CSV paths are relative to `base_dir`.
/// Returns the IR (if there were no errors) and all diagnostics, sorted.
#[cfg(test)]
pub fn check(file: &str, src: &str, base_dir: &Path) -> (Option<Ir>, Diagnostics) {
    check_scoped(file, src, base_dir, &crate::front::files::Scope::SpecDir)
}

/// [`check`], with the folder CSV profiles must stay inside.
pub fn check_scoped(
    file: &str,
    src: &str,
    base_dir: &Path,
    scope: &crate::front::files::Scope,
) -> (Option<Ir>, Diagnostics) {
    // A lone CR is a line break in YAML 1.2; as LF (same length, so every byte span holds)
    // the diagnostics count lines as the parser does. CRLF is left as it is.
    let src = &lone_cr_as_lf(src);
    let mut ctx = Ctx::new(file, src);
    ctx.scope = scope.clone();
    let ir = match syntax::parse(file, src) {
        Ok(root) => check_root(&mut ctx, &root, base_dir),
        Err(d) => {
            ctx.diags.push(*d);
            None
        }
    };
    let mut diags = ctx.diags;
    diags.sort();
    if diags.has_errors() {
        (None, diags)
    } else {
        (ir, diags)
    }
}

/// `src` with every CR that is not followed by LF replaced by LF.
fn lone_cr_as_lf(src: &str) -> std::borrow::Cow<'_, str> {
    let b = src.as_bytes();
    let lone = |i: usize| b[i] == b'\r' && b.get(i + 1) != Some(&b'\n');
    if !(0..b.len()).any(lone) {
        return src.into();
    }
    let out: Vec<u8> = (0..b.len())
        .map(|i| if lone(i) { b'\n' } else { b[i] })
        .collect();
    // Only an ASCII byte changed, so the text is still UTF-8.
    String::from_utf8(out).expect("UTF-8 kept").into()
}

const TOP_KEYS: &[&str] = &[
    "sagnac",
    "gyro",
    "description",
    "datasheet",
    "model",
    "scenes",
    "imu",
];

fn check_root(ctx: &mut Ctx, root: &Node, base_dir: &Path) -> Option<Ir> {
    if root.kind == Kind::Null {
        ctx.error(
            0..0,
            "the spec has no content (only comments or blank lines)",
        )
        .add_help("a spec starts with `sagnac: 1` and `gyro: NAME`; see spec/minimal.yaml");
        return None;
    }
    let top = Fields::read(ctx, root, "", 0..0, TOP_KEYS)?;
    let digital = output::peek_digital(root);
    let version = format_version(ctx, &top);
    let gyro = top
        .req(ctx, "gyro", "VG910Q")
        .and_then(|n| name_text(ctx, n, "gyro"));
    let description = top
        .opt("description")
        .and_then(|n| name_text(ctx, n, "description"));
    let datasheet = top
        .req(
            ctx,
            "datasheet",
            "{range: 150 deg/s, scale_factor: 7 mV/(deg/s)}",
        )
        .and_then(|n| check_datasheet(ctx, n, top.key_span("datasheet"), digital));
    let model = top
        .req(ctx, "model", "{noise: {arw: 0.04 deg/sqrt(h)}}")
        .and_then(|n| check_model(ctx, n, top.key_span("model"), datasheet.as_ref()));
    // A digital gyro's scale factor is 1/LSB (datasheet and model must agree).
    let mut datasheet = datasheet;
    if let (Some(ds), Some(Some(d))) = (
        datasheet.as_mut(),
        model.as_ref().map(|m| m.output.digital.as_ref()),
    ) {
        output::digital_scale_factor(ctx, ds, d);
    }
    let imu = match top.opt("imu") {
        Some(n) => {
            let shared = imu::Shared {
                model_node: top.opt("model").map(|m| (m, top.key_span("model"))),
                model: model.as_ref(),
                datasheet: datasheet.as_ref(),
            };
            imu::check_imu(ctx, n, top.key_span("imu"), &shared).map(Some)
        }
        None => Some(None),
    };
    // An IMU's scenes name its axes (x, y, z while a broken `imu:` has none).
    let axes = top.opt("imu").map(|_| match &imu {
        Some(Some(i)) => i.axes.clone(),
        _ => ["x", "y", "z"].map(String::from),
    });
    let scenes = match top.opt("scenes") {
        Some(n) => {
            // Still report scene problems even when the model is broken.
            let dummy = dummy_model();
            let m = model.as_ref().unwrap_or(&dummy);
            scenes::check_scenes(ctx, n, top.key_span("scenes"), base_dir, m, axes.as_ref())
        }
        None => Some((Vec::new(), Vec::new())),
    };
    let (version, gyro, datasheet, model, (scenes, csvs), imu) =
        (version?, gyro?, datasheet?, model?, scenes?, imu?);
    let mut files_read = vec![std::path::PathBuf::from(&ctx.file)];
    files_read.extend(csvs);
    let ir = Ir {
        file: ctx.file.clone(),
        files_read,
        format_version: version,
        gyro,
        description,
        datasheet,
        model,
        scenes,
        imu,
    };
    rules::cross_check(ctx, &ir);
    if !ctx.diags.has_errors() {
        runs::check_runs(ctx, &ir, top.key_span("model"));
    }
    Some(ir)
}

fn format_version(ctx: &mut Ctx, top: &Fields) -> Option<u32> {
    let Some((k, v)) = top.get("sagnac") else {
        ctx.error(0..0, "missing the format-version key `sagnac: 1`")
            .add_help("put `sagnac: 1` on the first line of the spec");
        return None;
    };
    match v.kind {
        Kind::Int(1) => Some(FORMAT_VERSION),
        Kind::Int(n) => {
            ctx.error(
                v.span.clone(),
                format!("unsupported spec format version {n}; this sagnac reads version {FORMAT_VERSION}"),
            );
            None
        }
        _ => {
            let span = if v.span.is_empty() {
                k.span.clone()
            } else {
                v.span.clone()
            };
            ctx.error(
                span,
                format!(
                    "`sagnac` is the format version, an integer; found {}",
                    v.kind.describe()
                ),
            )
            .add_help("write `sagnac: 1`");
            None
        }
    }
}

fn name_text(ctx: &mut Ctx, n: &Node, what: &str) -> Option<String> {
    let s = match &n.kind {
        Kind::Str(s) => s.clone(),
        Kind::Int(_) | Kind::Float(_) => ctx.src.get(n.span.clone()).unwrap_or("").to_owned(),
        _ => {
            ctx.wrong_type(n, what, "a string");
            return None;
        }
    };
    if s.trim().is_empty() {
        ctx.error(n.span.clone(), format!("`{what}` must not be empty"));
        return None;
    }
    Some(s)
}

/// A required quantity key.
fn req_q(ctx: &mut Ctx, f: &Fields, key: &str, ex: &Expect) -> Option<Quantity> {
    let n = f.req(ctx, key, ex.example)?;
    quantity(ctx, n, &f.child(key), ex)
}

/// An optional quantity key: `Ok(None)` if absent, `Err(())` if present but wrong.
fn opt_q(ctx: &mut Ctx, f: &Fields, key: &str, ex: &Expect) -> Result<Option<Quantity>, ()> {
    match f.opt(key) {
        Some(n) => quantity(ctx, n, &f.child(key), ex).map(Some).ok_or(()),
        None => Ok(None),
    }
}

const MODEL_KEYS: &[&str] = &["noise", "turn_on", "thermal", "output", "spread"];

fn check_model(
    ctx: &mut Ctx,
    node: &Node,
    owner: std::ops::Range<usize>,
    ds: Option<&Datasheet>,
) -> Option<Model> {
    let f = Fields::read(ctx, node, "model", owner, MODEL_KEYS)?;
    let noise = match f.opt("noise") {
        Some(n) => check_noise(ctx, n, f.key_span("noise")),
        None => Some(empty_noise()),
    };
    let turn_on = match f.opt("turn_on") {
        Some(n) => check_turn_on(ctx, n, f.key_span("turn_on")),
        None => Some(TurnOn {
            bias: None,
            scale_factor: None,
        }),
    };
    let thermal = match f.opt("thermal") {
        Some(n) => check_thermal(ctx, n, f.key_span("thermal")).map(Some),
        None => Some(None),
    };
    let output = match f.opt("output") {
        Some(n) => output::check_output(ctx, n, f.key_span("output"), ds),
        None => Some(Output {
            saturation: true,
            adc_resolution: None,
            filter: None,
            digital: None,
        }),
    };
    let spread = match f.opt("spread") {
        Some(n) => spread::check_spread(
            ctx,
            n,
            f.key_span("spread"),
            noise.as_ref(),
            thermal.as_ref().map(Option::as_ref),
        )
        .map(Some),
        None => Some(None),
    };
    Some(Model {
        noise: noise?,
        turn_on: turn_on?,
        thermal: thermal?,
        output: output?,
        spread: spread?,
    })
}

fn empty_noise() -> Noise {
    Noise {
        quantization: None,
        arw: None,
        bias_instability: None,
        rrw: None,
        rate_ramp: None,
        gauss_markov: Vec::new(),
    }
}

/// A stand-in model so scenes can still be checked when the model section has errors.
fn dummy_model() -> Model {
    Model {
        noise: empty_noise(),
        turn_on: TurnOn {
            bias: None,
            scale_factor: None,
        },
        thermal: None,
        output: Output {
            saturation: true,
            adc_resolution: None,
            filter: None,
            digital: None,
        },
        spread: None,
    }
}

const NOISE_KEYS: &[&str] = &[
    "quantization",
    "arw",
    "bias_instability",
    "rrw",
    "rate_ramp",
    "gauss_markov",
    "std_err",
];
const QUANTIZATION: Expect = Expect::new("quantization", "rad", "0.14 arcsec", Sign::NonNeg);
const RRW: Expect = Expect::new("RRW", "rad/s/sqrt(s)", "1.25 deg/h/sqrt(h)", Sign::NonNeg);
const RATE_RAMP: Expect = Expect::new("rate ramp", "rad/s/s", "0.5 deg/h/h", Sign::NonNeg);
const BIAS_INSTABILITY: Expect = Expect::new("bias instability", "rad/s", "1 deg/h", Sign::NonNeg);
const BI_WINDOW: Expect = Expect::new("τ window", "s", "0.1 s .. 1e4 s", Sign::Pos);
const PER_DECADE: Expect = Expect::new("sections per decade", "1", "2", Sign::Pos);
const GM_SIGMA: Expect = Expect::new("Gauss-Markov sigma", "rad/s", "0.5 deg/h", Sign::NonNeg);
const GM_TAU: Expect = Expect::new("correlation time", "s", "100 s", Sign::Pos);

fn check_noise(ctx: &mut Ctx, node: &Node, owner: std::ops::Range<usize>) -> Option<Noise> {
    let f = Fields::read(ctx, node, "model.noise", owner, NOISE_KEYS)?;
    let quantization = opt_q(ctx, &f, "quantization", &QUANTIZATION);
    let arw = opt_q(ctx, &f, "arw", &ARW);
    let rrw = opt_q(ctx, &f, "rrw", &RRW);
    let rate_ramp = opt_q(ctx, &f, "rate_ramp", &RATE_RAMP);
    let bias_instability = match f.get("bias_instability") {
        Some((k, n)) if n.kind != Kind::Null => check_bias_instability(ctx, n, k.span.clone())
            .map(Some)
            .ok_or(()),
        _ => Ok(None),
    };
    let gauss_markov = match f.opt("gauss_markov") {
        Some(n) => check_gm(ctx, n),
        None => Some(Vec::new()),
    };
    let std_err = match f.opt("std_err") {
        Some(n) => check_noise_std_err(ctx, n, f.key_span("std_err")),
        None => Some(()),
    };
    std_err?;
    Some(Noise {
        quantization: quantization.ok()?,
        arw: arw.ok()?,
        bias_instability: bias_instability.ok()?,
        rrw: rrw.ok()?,
        rate_ramp: rate_ramp.ok()?,
        gauss_markov: gauss_markov?,
    })
}

/// `std_err:` (written by `sagnac identify`): 1σ standard errors of the identified terms,
/// checked like the terms themselves; informational, the model does not use them.
fn check_noise_std_err(ctx: &mut Ctx, node: &Node, owner: std::ops::Range<usize>) -> Option<()> {
    let keys = [
        "quantization",
        "arw",
        "bias_instability",
        "rrw",
        "rate_ramp",
    ];
    let f = Fields::read(ctx, node, "model.noise.std_err", owner, &keys)?;
    let checks = [
        opt_q(ctx, &f, "quantization", &QUANTIZATION),
        opt_q(ctx, &f, "arw", &ARW),
        opt_q(ctx, &f, "bias_instability", &BIAS_INSTABILITY),
        opt_q(ctx, &f, "rrw", &RRW),
        opt_q(ctx, &f, "rate_ramp", &RATE_RAMP),
    ];
    checks.iter().all(Result::is_ok).then_some(())
}

/// Default τ window of the bias-instability generator, s (math-reference §1.3c).
const BI_WINDOW_DEFAULT: (f64, f64) = (0.1, 1e4);
const BI_PER_DECADE_DEFAULT: f64 = 2.0;

fn check_bias_instability(
    ctx: &mut Ctx,
    node: &Node,
    owner: std::ops::Range<usize>,
) -> Option<BiasInstability> {
    let default_window = Interval {
        lo: BI_WINDOW_DEFAULT.0,
        hi: BI_WINDOW_DEFAULT.1,
        span: 0..0,
        text: String::new(),
    };
    if !matches!(node.kind, Kind::Map(_)) {
        let value = quantity(ctx, node, "model.noise.bias_instability", &BIAS_INSTABILITY)?;
        return Some(BiasInstability {
            value,
            window: default_window,
            sections_per_decade: Quantity::default_value(BI_PER_DECADE_DEFAULT),
        });
    }
    let path = "model.noise.bias_instability";
    let f = Fields::read(
        ctx,
        node,
        path,
        owner,
        &["value", "window", "sections_per_decade"],
    )?;
    let value = req_q(ctx, &f, "value", &BIAS_INSTABILITY);
    let window = match f.opt("window") {
        Some(n) => interval(ctx, n, &f.child("window"), &BI_WINDOW),
        None => Some(default_window),
    };
    let per_decade = match opt_q(ctx, &f, "sections_per_decade", &PER_DECADE) {
        Ok(Some(q)) => {
            if q.si < 1.0 {
                ctx.warning(
                    q.span.clone(),
                    format!("{} sections per decade leave a rippled floor", q.text),
                )
                .add_note("ADEV ripple: ±16.6 % at 0.5 per decade, ±1 % at 1, ±0.004 % at 2 (math-reference §1.3c)");
            }
            Some(q)
        }
        Ok(None) => Some(Quantity::default_value(BI_PER_DECADE_DEFAULT)),
        Err(()) => None,
    };
    Some(BiasInstability {
        value: value?,
        window: window?,
        sections_per_decade: per_decade?,
    })
}

fn check_gm(ctx: &mut Ctx, node: &Node) -> Option<Vec<GaussMarkov>> {
    let Kind::Seq(items) = &node.kind else {
        ctx.wrong_type(
            node,
            "model.noise.gauss_markov",
            "a list of `{sigma, correlation_time}` terms",
        );
        return None;
    };
    let max = sagnac_runtime::model::MAX_GAUSS_MARKOV_TERMS;
    if items.len() > max {
        ctx.error(
            node.span.clone(),
            format!(
                "`model.noise.gauss_markov` has {} terms; a model may have at most {max}",
                items.len()
            ),
        )
        .add_help("a sum of many GM terms with spread correlation times is `bias_instability` (with its `window`)");
        return None;
    }
    let mut out = Vec::new();
    let mut ok = true;
    for (i, item) in items.iter().enumerate() {
        let path = format!("model.noise.gauss_markov[{i}]");
        let Some(f) = Fields::read(
            ctx,
            item,
            &path,
            item.span.clone(),
            &["sigma", "correlation_time"],
        ) else {
            ok = false;
            continue;
        };
        let sigma = req_q(ctx, &f, "sigma", &GM_SIGMA);
        let tau = req_q(ctx, &f, "correlation_time", &GM_TAU);
        match (sigma, tau) {
            (Some(sigma), Some(correlation_time)) => out.push(GaussMarkov {
                sigma,
                correlation_time,
            }),
            _ => ok = false,
        }
    }
    ok.then_some(out)
}

pub(crate) const TURN_ON_BIAS: Expect =
    Expect::new("turn-on bias", "rad/s", "10 deg/h", Sign::NonNeg);
pub(crate) const TURN_ON_SF: Expect =
    Expect::new("turn-on scale-factor error", "1", "0.1 %", Sign::NonNeg);

fn check_turn_on(ctx: &mut Ctx, node: &Node, owner: std::ops::Range<usize>) -> Option<TurnOn> {
    let f = Fields::read(ctx, node, "model.turn_on", owner, &["bias", "scale_factor"])?;
    let bias = opt_q(ctx, &f, "bias", &TURN_ON_BIAS);
    let scale_factor = opt_q(ctx, &f, "scale_factor", &TURN_ON_SF);
    Some(TurnOn {
        bias: bias.ok()?,
        scale_factor: scale_factor.ok()?,
    })
}

const THERMAL_KEYS: &[&str] = &[
    "warmup_time_constant",
    "reference",
    "calibrated_range",
    "bias_t",
    "bias_tdot",
    "sf_t",
    "sf_tdot",
    "std_err",
];
const WARMUP: Expect = Expect::new("warm-up time constant", "s", "600 s", Sign::Pos);
const REFERENCE: Expect = Expect::new("reference temperature", "K", "25 degC", Sign::Pos);

const BIAS_T: PolyExpect = PolyExpect::thermal(Bias, DT, "0.5 deg/h + 0.08 deg/h/K*dT");
const BIAS_TDOT: PolyExpect = PolyExpect::thermal(Bias, Tdot, "1.5 deg/h/(K/min)*Tdot");
const SF_T: PolyExpect = PolyExpect::thermal(ScaleFactor, DT, "50 ppm/K*dT + 0.2 ppm/K^2*dT^2");
const SF_TDOT: PolyExpect = PolyExpect::thermal(ScaleFactor, Tdot, "20 ppm/(K/min)*Tdot");

fn check_thermal(ctx: &mut Ctx, node: &Node, owner: std::ops::Range<usize>) -> Option<Thermal> {
    let f = Fields::read(ctx, node, "model.thermal", owner, THERMAL_KEYS)?;
    let warmup = req_q(ctx, &f, "warmup_time_constant", &WARMUP);
    let reference = req_q(ctx, &f, "reference", &REFERENCE);
    let calibrated = f
        .req(ctx, "calibrated_range", TEMPERATURE_RANGE.example)
        .and_then(|n| interval(ctx, n, "model.thermal.calibrated_range", &TEMPERATURE_RANGE));
    let p = |ctx: &mut Ctx, key: &str, pe: &PolyExpect| match f.opt(key) {
        Some(n) => poly(ctx, n, &f.child(key), pe),
        None => Some(Poly::zero(pe.coef_units.len())),
    };
    let bias_t = p(ctx, "bias_t", &BIAS_T);
    let bias_tdot = p(ctx, "bias_tdot", &BIAS_TDOT);
    let sf_t = p(ctx, "sf_t", &SF_T);
    let sf_tdot = p(ctx, "sf_tdot", &SF_TDOT);
    // `std_err:` (written by `sagnac calibrate`): 1σ standard errors of the coefficients,
    // checked like the polynomials; informational, the model does not use them.
    let std_err = match f.opt("std_err") {
        Some(n) => Fields::read(
            ctx,
            n,
            "model.thermal.std_err",
            f.key_span("std_err"),
            &["bias_t", "bias_tdot", "sf_t", "sf_tdot"],
        )
        .and_then(|se| {
            let mut ok = true;
            for (key, pe) in [
                ("bias_t", &BIAS_T),
                ("bias_tdot", &BIAS_TDOT),
                ("sf_t", &SF_T),
                ("sf_tdot", &SF_TDOT),
            ] {
                if let Some(n) = se.opt(key) {
                    ok &= poly(ctx, n, &se.child(key), pe).is_some();
                }
            }
            ok.then_some(())
        }),
        None => Some(()),
    };
    std_err?;
    Some(Thermal {
        warmup_time_constant: warmup?,
        reference: reference?,
        calibrated_range: calibrated?,
        bias_t: bias_t?,
        bias_tdot: bias_tdot?,
        sf_t: sf_t?,
        sf_tdot: sf_tdot?,
    })
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_digital;
