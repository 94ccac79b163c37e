//! What an IMU scene adds to a single-axis one: `attitude:` (which body axis is up, or roll,
//! pitch and heading), `latitude:` (Earth rate), rate steps that name their table axis
//! (`rates: [{+z: 10 deg/s}, {-x: 10 deg/s}]`) and the built-in multi-position test
//! (`profile: twelve_position`). The table axis is vertical, so a step's axis is also its up.

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};
use std::ops::Range;

use super::reader::{Ctx, Fields};
use super::value::{Expect, Sign, quantity};
use crate::front::syntax::{Kind, Node};
use crate::ir::imu::{ForceAxis, Motion, Pose};
use crate::ir::{Quantity, RateProfile};

const RATE: Expect = Expect::new("angular rate", "rad/s", "10 deg/s", Sign::Any);
const ANGLE: Expect = Expect::new("attitude angle", "rad", "10 deg", Sign::Any);
const LATITUDE: Expect = Expect::new("latitude", "rad", "45 deg", Sign::Any);
const DWELL: Expect = Expect::new("dwell time", "s", "100 s", Sign::Pos);
const FORCE: Expect = Expect::new("specific force", "m/s^2", "1 g", Sign::Any);
const FORCE_FREQUENCY: Expect = Expect::new("frequency", "Hz", "0.5 Hz", Sign::Pos);
/// Beyond it a specific force is a unit slip (shock tables aside, IMUs range to ±50 g).
const FORCE_LIMIT_G: f64 = 100.0;
const TABLE_RATE: Expect = Expect::new("table rate", "rad/s", "10 deg/s", Sign::Pos);
/// The scene keys only an IMU spec takes.
pub(super) const IMU_SCENE_KEYS: &[&str] = &["attitude", "latitude", "profile", "specific_force"];
/// The built-in profiles: how many static positions each has.
const PROFILES: &[(&str, usize)] = &[("six_position", 6), ("twelve_position", 12)];
const ATTITUDE_HELP: &str = "write `attitude: +z up` (a body axis, signed), or `{roll: 10 deg, pitch: 0 deg, heading: 0 deg}`";

/// A built-in profile's expansion: the scene's duration, rate and step poses.
pub(super) struct Builtin {
    pub duration: Quantity,
    pub rate: RateProfile,
    pub poses: Vec<Pose>,
    pub name: String,
}

fn unit(k: usize, s: f64) -> [f64; 3] {
    let mut v = [0.0; 3];
    v[k] = s;
    v
}

fn sign_text(s: f64) -> &'static str {
    if s > 0.0 { "+" } else { "-" }
}

/// Axis `k` (signed) up; north along the next axis (x after z).
fn face(axes: &[String; 3], k: usize, s: f64) -> Pose {
    Pose {
        up: unit(k, s),
        north: unit((k + 1) % 3, 1.0),
        text: format!("{}{} up", sign_text(s), axes[k]),
    }
}

/// `+z`, `-x`, `y` (meaning `+y`), `−z`: (axis index, sign), or `None`.
fn signed_axis(text: &str, axes: &[String; 3]) -> Option<(usize, f64)> {
    let t = text.trim();
    let (s, name) = if let Some(r) = t.strip_prefix('+') {
        (1.0, r)
    } else if let Some(r) = t.strip_prefix('-').or_else(|| t.strip_prefix('−')) {
        (-1.0, r)
    } else {
        (1.0, t)
    };
    axes.iter().position(|a| a == name.trim()).map(|k| (k, s))
}

/// The `attitude:` of a scene.
fn attitude(ctx: &mut Ctx, node: &Node, path: &str, axes: &[String; 3]) -> Option<Pose> {
    if let Kind::Str(s) = &node.kind {
        let words: Vec<&str> = s.split_whitespace().collect();
        let parsed = match words.as_slice() {
            [a, "up"] => signed_axis(a, axes),
            [a, "down"] => signed_axis(a, axes).map(|(k, s)| (k, -s)),
            _ => None,
        };
        let Some((k, s)) = parsed else {
            ctx.error(
                node.span.clone(),
                format!(
                    "`{path}`: `{s}` is not an attitude (axes {})",
                    axes.join(", ")
                ),
            )
            .add_help(ATTITUDE_HELP);
            return None;
        };
        return Some(face(axes, k, s));
    }
    if !matches!(node.kind, Kind::Map(_)) {
        ctx.wrong_type(node, path, "`+z up` or `{roll, pitch, heading}`");
        return None;
    }
    let f = Fields::read(
        ctx,
        node,
        path,
        node.span.clone(),
        &["roll", "pitch", "heading"],
    )?;
    let mut angle = |key: &str, limit: f64, shown: &str| -> Option<f64> {
        let Some(n) = f.opt(key) else {
            return Some(0.0);
        };
        let q = quantity(ctx, n, &f.child(key), &ANGLE)?;
        if q.si.abs() > limit * (1.0 + 1e-12) {
            ctx.error(
                q.span.clone(),
                format!("`{}` is `{}`, outside ±{shown}", f.child(key), q.text),
            );
            return None;
        }
        Some(q.si)
    };
    let (phi, theta, psi) = (
        angle("roll", PI, "180 deg"),
        angle("pitch", FRAC_PI_2, "90 deg"),
        angle("heading", 2.0 * PI, "360 deg"),
    );
    let (phi, theta, psi) = (phi?, theta?, -psi?);
    // Level body frame north–west–up; C_b^L = Rz(ψ)·Ry(θ)·Rx(φ), ψ = −heading (compass).
    let (sf, cf, st, ct, sp, cp) = (
        phi.sin(),
        phi.cos(),
        theta.sin(),
        theta.cos(),
        psi.sin(),
        psi.cos(),
    );
    Some(Pose {
        up: [-st, sf * ct, cf * ct],
        north: [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        text: format!(
            "roll {phi:.6} rad, pitch {theta:.6} rad, heading {:.6} rad",
            -psi
        ),
    })
}

/// Whether a `rate:` value is `{steps: {rates: [...]}}` with a mapping among its rates.
pub(super) fn names_axes(rate: &Node) -> bool {
    let Some([(k, v)]) = rate.as_map() else {
        return false;
    };
    let rates = v
        .as_map()
        .and_then(|m| m.iter().find(|(k, _)| k.key_text() == "rates"));
    k.key_text() == "steps"
        && rates.is_some_and(|(_, r)| {
            matches!(&r.kind, Kind::Seq(items) if items.iter().any(|i| i.as_map().is_some()))
        })
}

/// `steps: {dwell, rates: [{+z: 10 deg/s}, ...]}`: the rates and each step's pose (the
/// caller bounds the number of steps).
pub(super) fn axis_steps(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    axes: &[String; 3],
) -> Option<(RateProfile, Vec<Pose>)> {
    let (k, v) = &node.as_map()?[0];
    let sub = format!("{path}.steps");
    let f = Fields::read(ctx, v, &sub, k.span.clone(), &["dwell", "rates"])?;
    let dwell = f
        .req(ctx, "dwell", DWELL.example)
        .and_then(|n| quantity(ctx, n, &f.child("dwell"), &DWELL));
    let Some(Kind::Seq(items)) = f.opt("rates").map(|n| &n.kind) else {
        return None;
    };
    let mut rates = Vec::new();
    let mut poses = Vec::new();
    let mut ok = true;
    for (i, it) in items.iter().enumerate() {
        let p = format!("{}[{i}]", f.child("rates"));
        let step = match it.as_map() {
            Some([(a, r)]) => {
                match signed_axis(&a.key_text(), axes) {
                    Some((k, s)) => quantity(ctx, r, &p, &RATE).map(|q| (q, face(axes, k, s))),
                    None => {
                        ctx.error(
                        a.span.clone(),
                        format!("`{p}`: `{}` is not a table axis ({})", a.key_text(), axes.join(", ")),
                    )
                    .add_help("name the body axis that points up, along the table axis: `{+z: 10 deg/s}`");
                        None
                    }
                }
            }
            _ => {
                ctx.wrong_type(it, &p, "one `{axis: rate}` pair, like `{+z: 10 deg/s}`");
                None
            }
        };
        match step {
            Some((q, pose)) => {
                rates.push(q);
                poses.push(pose);
            }
            None => ok = false,
        }
    }
    let dwell = dwell?;
    ok.then_some((RateProfile::Steps { dwell, rates }, poses))
}

/// `profile: twelve_position` or `{twelve_position: {dwell: 100 s, table_rate: 10 deg/s}}`:
/// the 6 or 12 static positions (each axis up and down; then gravity at 45° between each
/// pair of axes, both ways), then each axis up and down turning at +rate and −rate.
pub(super) fn builtin(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    axes: &[String; 3],
) -> Option<Builtin> {
    let (name, name_span, settings) = match &node.kind {
        Kind::Str(s) => (s.trim().to_owned(), node.span.clone(), None),
        Kind::Map(e) if e.len() == 1 => (e[0].0.key_text(), e[0].0.span.clone(), Some(&e[0].1)),
        _ => {
            ctx.wrong_type(
                node,
                path,
                "`twelve_position` or `{twelve_position: {dwell, table_rate}}`",
            );
            return None;
        }
    };
    let Some(&(_, positions)) = PROFILES.iter().find(|(n, _)| *n == name) else {
        let names: Vec<&str> = PROFILES.iter().map(|(n, _)| *n).collect();
        ctx.error(name_span, format!("`{path}`: no built-in profile `{name}`"))
            .add_help(format!("one of: {}", names.join(", ")));
        return None;
    };
    let sub = format!("{path}.{name}");
    let (mut dwell, mut rate) = (
        Quantity::default_value(60.0),
        Quantity::default_value(10.0 * PI / 180.0),
    );
    if let Some(n) = settings.filter(|n| n.kind != Kind::Null) {
        let f = Fields::read(ctx, n, &sub, name_span, &["dwell", "table_rate"])?;
        let d = f
            .opt("dwell")
            .map(|n| quantity(ctx, n, &f.child("dwell"), &DWELL));
        let r = f
            .opt("table_rate")
            .map(|n| quantity(ctx, n, &f.child("table_rate"), &TABLE_RATE));
        if let Some(d) = d {
            dwell = d?;
        }
        if let Some(r) = r {
            rate = r?;
        }
    }
    let mut poses: Vec<Pose> = (0..3)
        .flat_map(|k| [1.0, -1.0].map(|s| face(axes, k, s)))
        .collect();
    if positions == 12 {
        for (a, b) in [(0, 1), (1, 2), (2, 0)] {
            for s in [1.0, -1.0] {
                let mut up = [0.0; 3];
                (up[a], up[b]) = (s * FRAC_1_SQRT_2, s * FRAC_1_SQRT_2);
                poses.push(Pose {
                    up,
                    north: unit(3 - a - b, 1.0),
                    text: format!("{0}{1}{0}{2} up", sign_text(s), axes[a], axes[b]),
                });
            }
        }
    }
    let zero = Quantity::default_value(0.0);
    let mut rates = vec![zero; positions];
    for k in 0..3 {
        for s in [1.0, -1.0] {
            for turn in [1.0, -1.0] {
                // Turning +rate, then −rate, about the body axis (not about up): the
                // runtime's `standard_dwells` order.
                poses.push(face(axes, k, s));
                rates.push(Quantity {
                    si: turn * s * rate.si,
                    ..rate.clone()
                });
            }
        }
    }
    let n = rates.len();
    Some(Builtin {
        duration: Quantity {
            si: n as f64 * dwell.si,
            span: dwell.span.clone(),
            text: format!("{n} × {}", dwell.text),
        },
        rate: RateProfile::Steps { dwell, rates },
        poses,
        name,
    })
}

/// The IMU part of a scene: `None` after an error. `rate` is the checked rate profile.
pub(super) fn motion(
    ctx: &mut Ctx,
    f: &Fields,
    axes: &[String; 3],
    rate: Option<&RateProfile>,
    step_poses: Vec<Pose>,
    profile: Option<String>,
) -> Option<Motion> {
    let attitude = match f.opt("attitude") {
        Some(n) => attitude(ctx, n, &f.child("attitude"), axes),
        None => Some(face(axes, 2, 1.0)),
    };
    let latitude = match f.opt("latitude") {
        None => Some(None),
        Some(n) => quantity(ctx, n, &f.child("latitude"), &LATITUDE).and_then(|q| {
            if q.si.abs() > FRAC_PI_2 * (1.0 + 1e-12) {
                ctx.error(
                    q.span.clone(),
                    format!("`{}` is `{}`, outside ±90 deg", f.child("latitude"), q.text),
                );
                return None;
            }
            if matches!(rate, Some(RateProfile::Sinusoid { .. } | RateProfile::Table(_))) {
                ctx.error(
                    q.span.clone(),
                    format!(
                        "`{}`: the Earth rate needs a static, constant or stepped table rate",
                        f.child("latitude")
                    ),
                )
                .add_help("the horizontal Earth rate turns with the table; sagnac follows it only for piecewise-constant rates");
                return None;
            }
            Some(Some(q))
        }),
    };
    let specific_force = match f.get("specific_force") {
        None => Some(None),
        Some((k, n)) => force(ctx, n, &f.child("specific_force"), k.span.clone(), axes).map(Some),
    };
    Some(Motion {
        attitude: attitude?,
        latitude: latitude?,
        step_poses,
        profile,
        specific_force: specific_force?,
    })
}

/// `specific_force: {x: 0 g, y: 0.2 g, z: {mean: 1 g, amplitude: 0.5 g, frequency: 0.2 Hz}}`:
/// every axis, each a constant or a mean plus a sinusoid.
fn force(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    owner: Range<usize>,
    axes: &[String; 3],
) -> Option<Vec<ForceAxis>> {
    let names: Vec<&str> = axes.iter().map(String::as_str).collect();
    let f = Fields::read(ctx, node, path, owner, &names)?;
    let out: Vec<Option<ForceAxis>> = (names.iter())
        .map(|a| {
            let n = f.req(ctx, a, "1 g")?;
            force_axis(ctx, n, &f.child(a))
        })
        .collect();
    out.into_iter().collect()
}

fn force_axis(ctx: &mut Ctx, node: &Node, path: &str) -> Option<ForceAxis> {
    let zero = || Quantity::default_value(0.0);
    let axis = if matches!(node.kind, Kind::Map(_)) {
        let known = ["mean", "amplitude", "frequency"];
        let f = Fields::read(ctx, node, path, node.span.clone(), &known)?;
        let q = |ctx: &mut Ctx, key: &str, ex: &Expect| match f.opt(key) {
            Some(n) => quantity(ctx, n, &f.child(key), ex),
            None => Some(zero()),
        };
        let (mean, amplitude) = (q(ctx, "mean", &FORCE), q(ctx, "amplitude", &FORCE));
        let frequency = match (f.opt("amplitude"), f.opt("frequency")) {
            (Some(_), None) => f.req(ctx, "frequency", "0.5 Hz").map(|_| zero()),
            _ => q(ctx, "frequency", &FORCE_FREQUENCY),
        };
        ForceAxis {
            mean: mean?,
            amplitude: amplitude?,
            frequency: frequency?,
        }
    } else {
        ForceAxis {
            mean: quantity(ctx, node, path, &FORCE)?,
            amplitude: zero(),
            frequency: zero(),
        }
    };
    let peak = axis.mean.si.abs() + axis.amplitude.si.abs();
    let g = sagnac_runtime::imu::scene::STANDARD_GRAVITY;
    if peak > FORCE_LIMIT_G * g {
        let span = if node.span.is_empty() {
            axis.mean.span.clone()
        } else {
            node.span.clone()
        };
        ctx.error(
            span,
            format!(
                "`{path}` reaches {:.0} g, beyond ±{FORCE_LIMIT_G} g",
                peak / g
            ),
        )
        .add_help("a specific force in g or m/s^2, e.g. `1 g` or `9.81 m/s^2`");
        return None;
    }
    Some(axis)
}

/// A single-gyro spec's scene with an IMU key: an error at each.
pub(super) fn refuse_imu_keys(ctx: &mut Ctx, f: &Fields) -> bool {
    let mut ok = true;
    for key in IMU_SCENE_KEYS {
        if let Some((k, _)) = f.get(key) {
            ctx.error(
                k.span.clone(),
                format!("`{}` applies to an IMU spec only", f.child(key)),
            )
            .add_help("add an `imu:` section (`imu: {axes: [x, y, z]}`), or remove the key");
            ok = false;
        }
    }
    ok
}

/// A profile's scene must not also give what the profile sets.
pub(super) fn refuse_with_profile(ctx: &mut Ctx, f: &Fields, profile: Range<usize>) -> bool {
    let mut ok = true;
    for key in ["duration", "rate", "attitude", "specific_force"] {
        if let Some((k, _)) = f.get(key) {
            ctx.error(
                k.span.clone(),
                format!("`{}`: the built-in profile sets it", f.child(key)),
            )
            .label(profile.clone(), "the profile")
            .add_help("remove the key, or write the scene without `profile:`");
            ok = false;
        }
    }
    ok
}
