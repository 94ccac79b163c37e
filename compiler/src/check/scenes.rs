//! Scenes: sampling, the angular-rate profile, the ambient-temperature profile, the seed.

use std::ops::Range;
use std::path::{Path, PathBuf};

use super::csv::read_table;
use super::motion;
use super::reader::{Ctx, Fields};
use super::value::{Expect, Sign, quantity};
use crate::front::syntax::{Kind, Node};
use crate::ir::{
    AmbientProfile, Budget, Model, Quantity, RateProfile, Scene, SineComponent, Table,
};

const SCENE_KEYS: &[&str] = &[
    "sample_rate",
    "duration",
    "rate",
    "ambient",
    "seed",
    "budget",
    "attitude",
    "latitude",
    "profile",
    "specific_force",
];
const SAMPLE_RATE: Expect = Expect::new("sample rate", "Hz", "100 Hz", Sign::Pos);
const DURATION: Expect = Expect::new("duration", "s", "24 h", Sign::Pos);
const RATE: Expect = Expect::new("angular rate", "rad/s", "10 deg/s", Sign::Any);
const AMPLITUDE: Expect = Expect::new("amplitude", "rad/s", "100 deg/s", Sign::NonNeg);
const FREQUENCY: Expect = Expect::new("frequency", "Hz", "0.1 Hz", Sign::Pos);
const PHASE: Expect = Expect::new("phase", "rad", "90 deg", Sign::Any);
const DWELL: Expect = Expect::new("dwell time", "s", "10 min", Sign::Pos);
const TEMP: Expect = Expect::new("temperature", "K", "20 degC", Sign::Pos);
const TEMP_RATE: Expect = Expect::new("temperature rate", "K/s", "1 K/min", Sign::Any);
const TIME: Expect = Expect::new("time", "s", "1 h", Sign::NonNeg);
const SOAK: Expect = Expect::new("soak time", "s", "2 h", Sign::Pos);
const BUDGET_ADEV: Expect = Expect::new("relative ADEV error", "1", "1 %", Sign::NonNeg);
const BUDGET_BIAS: Expect = Expect::new("bias error", "rad/s", "0.01 deg/h", Sign::NonNeg);

/// Largest number of samples a scene may have: sample indices must stay exact in f64.
const MAX_SAMPLES: f64 = 9.007_199_254_740_992e15; // 2^53
/// Largest number of expanded steps / breakpoints a profile may lower to (memory guard).
pub const MAX_BREAKPOINTS: f64 = 1e7;

/// Check the `scenes:` mapping; returns the scenes in file order and the CSV files read.
pub(crate) fn check_scenes(
    ctx: &mut Ctx,
    node: &Node,
    owner: Range<usize>,
    base_dir: &Path,
    model: &Model,
    axes: Option<&[String; 3]>,
) -> Option<(Vec<Scene>, Vec<PathBuf>)> {
    let Kind::Map(entries) = &node.kind else {
        ctx.wrong_type(node, "scenes", "a mapping from scene names to scenes");
        return None;
    };
    if entries.is_empty() {
        ctx.error(owner, "`scenes` is empty; remove it or add a scene");
        return None;
    }
    let mut out = Vec::new();
    let mut read = Vec::new();
    let mut ok = true;
    for (i, (k, v)) in entries.iter().enumerate() {
        let name = k.key_text();
        if let Some((first, _)) = entries[..i].iter().find(|(k0, _)| k0.key_text() == name) {
            ctx.error(k.span.clone(), format!("duplicate scene `{name}`"))
                .label(first.span.clone(), "first defined here");
            ok = false;
            continue;
        }
        let env = SceneEnv {
            base_dir,
            model,
            axes,
        };
        match check_scene(ctx, &name, k.span.clone(), v, &env, &mut read) {
            Some(s) => out.push(s),
            None => ok = false,
        }
    }
    ok.then_some((out, read))
}

/// What every scene of a spec is checked against.
struct SceneEnv<'a> {
    base_dir: &'a Path,
    model: &'a Model,
    /// The IMU's axes; `None` for a single-gyro spec.
    axes: Option<&'a [String; 3]>,
}

fn check_scene(
    ctx: &mut Ctx,
    name: &str,
    key_span: Range<usize>,
    node: &Node,
    env: &SceneEnv,
    read: &mut Vec<PathBuf>,
) -> Option<Scene> {
    let (base_dir, model) = (env.base_dir, env.model);
    let path = format!("scenes.{name}");
    let f = Fields::read(ctx, node, &path, key_span.clone(), SCENE_KEYS)?;
    let fs = req_quantity(ctx, &f, "sample_rate", SAMPLE_RATE.example, &SAMPLE_RATE);
    let builtin = match (env.axes, f.get("profile")) {
        (Some(axes), Some((k, n))) if n.kind != Kind::Null => {
            let ok = motion::refuse_with_profile(ctx, &f, k.span.clone());
            motion::builtin(ctx, n, &f.child("profile"), axes)
                .filter(|_| ok)
                .map(Some)
        }
        _ => Some(None),
    };
    let duration = match &builtin {
        Some(Some(b)) => Some(b.duration.clone()),
        Some(None) => req_quantity(ctx, &f, "duration", DURATION.example, &DURATION),
        None => None,
    };
    let samples_ok = match (&fs, &duration) {
        (Some(fs), Some(d)) => check_samples(ctx, fs, d, &path),
        _ => false,
    };
    let files = (base_dir, duration.as_ref());
    let mut step_poses = Vec::new();
    let rate = match (&builtin, env.axes, f.get("rate")) {
        (Some(Some(b)), _, _) => {
            step_poses = b.poses.clone();
            Some(b.rate.clone())
        }
        (_, Some(axes), Some((_, n))) if motion::names_axes(n) => {
            motion::axis_steps(ctx, n, &f.child("rate"), axes).and_then(|(r, p)| {
                step_poses = p;
                let RateProfile::Steps { dwell, .. } = &r else {
                    return None;
                };
                steps_within_limit(ctx, dwell, duration.as_ref()).then_some(r)
            })
        }
        _ => profile(ctx, &f, "rate", files, read, rate_profile, || {
            RateProfile::Static
        }),
    };
    let motion = match env.axes {
        Some(axes) => {
            let name = builtin
                .as_ref()
                .and_then(|b| b.as_ref().map(|b| b.name.clone()));
            motion::motion(ctx, &f, axes, rate.as_ref(), step_poses, name).map(Some)
        }
        None => motion::refuse_imu_keys(ctx, &f).then_some(None),
    };
    let ambient = profile(ctx, &f, "ambient", files, read, ambient_profile, || {
        default_ambient(model)
    });
    let seed = match f.opt("seed") {
        None => Some(0),
        Some(n) => match n.kind {
            Kind::Int(i) if (0..=i128::from(u64::MAX)).contains(&i) => Some(i as u64),
            Kind::Int(i) => {
                ctx.error(
                    n.span.clone(),
                    format!("`{}` must be from 0 to 2^64-1, found {i}", f.child("seed")),
                );
                None
            }
            _ => {
                ctx.wrong_type(n, &f.child("seed"), "an integer from 0 to 2^64-1");
                None
            }
        },
    };
    let budget = match f.get("budget") {
        Some((k, n)) if n.kind != Kind::Null => {
            scene_budget(ctx, n, &f.child("budget"), k.span.clone()).map(Some)
        }
        _ => Some(None),
    };
    if !samples_ok {
        return None;
    }
    Some(Scene {
        name: name.to_owned(),
        span: key_span,
        sample_rate: fs?,
        duration: duration?,
        rate: rate?,
        ambient: ambient?,
        seed: seed?,
        budget: budget?,
        motion: motion?,
    })
}

/// `budget: {adev: 1 %, bias: 0.01 deg/h}` (either key may be left out).
fn scene_budget(ctx: &mut Ctx, node: &Node, path: &str, owner: Range<usize>) -> Option<Budget> {
    let f = Fields::read(ctx, node, path, owner, &["adev", "bias"])?;
    let adev = f
        .opt("adev")
        .map(|n| quantity(ctx, n, &f.child("adev"), &BUDGET_ADEV));
    let bias = f
        .opt("bias")
        .map(|n| quantity(ctx, n, &f.child("bias"), &BUDGET_BIAS));
    Some(Budget {
        adev: adev.map_or(Some(None), |q| q.map(Some))?,
        bias: bias.map_or(Some(None), |q| q.map(Some))?,
    })
}

/// Without an `ambient:` key the gyro sits at the thermal reference (25 degC without a
/// thermal model, where the ambient does not matter).
fn default_ambient(model: &Model) -> AmbientProfile {
    let t = model.thermal.as_ref().map_or(298.15, |t| t.reference.si);
    AmbientProfile::Constant(Quantity::default_value(t))
}

fn check_samples(ctx: &mut Ctx, fs: &Quantity, d: &Quantity, path: &str) -> bool {
    // Rounded, as the runtime counts a run's samples (`validate_scene`).
    let n = (fs.si * d.si).round();
    if n < 2.0 {
        let msg = format!(
            "`{path}`: {} over {} gives {n} sample(s); a scene needs at least 2",
            fs.text, d.text
        );
        ctx.error(fs.span.clone(), msg)
            .label(d.span.clone(), "duration");
        return false;
    }
    if n >= MAX_SAMPLES {
        ctx.error(
            fs.span.clone(),
            format!("`{path}`: {n:e} samples is more than 2^53; shorten the scene"),
        );
        return false;
    }
    true
}

/// The single key of a `{kind: {...}}` mapping, or `None` after reporting.
fn one_of<'n>(
    ctx: &mut Ctx,
    node: &'n Node,
    path: &str,
    owner: Range<usize>,
    kinds: &[&str],
) -> Option<(&'n Node, &'n Node)> {
    let f = Fields::read(ctx, node, path, owner.clone(), kinds)?;
    let entries = f.entries();
    let written = node.as_map().map_or(0, <[_]>::len);
    if entries.is_empty() && written == 1 {
        // The one key was unknown and is reported already.
        return None;
    }
    if entries.len() != 1 {
        // Point at the second kind (the first one is labelled), or at the key if none.
        let (span, first) = match entries {
            [(k0, _), (k1, _), ..] => (k1.span.clone(), Some(k0.span.clone())),
            _ => (owner, None),
        };
        let d = ctx.error(
            span,
            format!(
                "`{path}` must name exactly one profile kind, found {}",
                entries.len()
            ),
        );
        d.add_help(format!("one of: {}", kinds.join(", ")));
        if let Some(first) = first {
            d.labels.push((first, "the first kind".into()));
        }
        return None;
    }
    Some(entries[0])
}

fn rate_profile(ctx: &mut Ctx, node: &Node, path: &str, sc: &mut Scope) -> Option<RateProfile> {
    let duration = sc.duration;
    match &node.kind {
        Kind::Str(s) if s.trim() == "static" => return Some(RateProfile::Static),
        Kind::Map(_) => {}
        _ => return quantity(ctx, node, path, &RATE).map(RateProfile::Constant),
    }
    let kinds = ["static", "constant", "steps", "sinusoid", "csv"];
    let (k, v) = one_of(ctx, node, path, sc.owner.clone(), &kinds)?;
    let sub = format!("{path}.{}", k.key_text());
    match k.key_text().as_str() {
        "static" => Some(RateProfile::Static),
        "constant" => quantity(ctx, v, &sub, &RATE).map(RateProfile::Constant),
        "steps" => {
            let f = Fields::read(ctx, v, &sub, k.span.clone(), &["dwell", "rates"])?;
            let dwell = req_quantity(ctx, &f, "dwell", DWELL.example, &DWELL);
            let rates = f
                .req(ctx, "rates", "[0 deg/s, 10 deg/s, -10 deg/s]")
                .and_then(|n| quantity_list(ctx, n, &f.child("rates"), &RATE));
            let (dwell, rates) = (dwell?, rates?);
            steps_within_limit(ctx, &dwell, duration).then_some(RateProfile::Steps { dwell, rates })
        }
        "sinusoid" => {
            let f = Fields::read(ctx, v, &sub, k.span.clone(), &["offset", "components"])?;
            let offset = match f.opt("offset") {
                Some(n) => quantity(ctx, n, &f.child("offset"), &RATE),
                None => Some(Quantity::default_value(0.0)),
            };
            let comps = f
                .req(
                    ctx,
                    "components",
                    "[{amplitude: 100 deg/s, frequency: 0.1 Hz}]",
                )
                .and_then(|n| sine_components(ctx, n, &f.child("components")));
            Some(RateProfile::Sinusoid {
                offset: offset?,
                components: comps?,
            })
        }
        "csv" => sc
            .csv(ctx, v, &sub, k.span.clone(), &RATE)
            .map(RateProfile::Table),
        _ => None,
    }
}

/// Whether `dwell` steps over `duration` stay within [`MAX_BREAKPOINTS`] (reported if not).
fn steps_within_limit(ctx: &mut Ctx, dwell: &Quantity, duration: Option<&Quantity>) -> bool {
    let Some(d) = duration else {
        return true;
    };
    let n = (d.si / dwell.si).ceil();
    if n > MAX_BREAKPOINTS {
        ctx.error(
            dwell.span.clone(),
            format!(
                "{n:e} steps of {} over {}: too many (at most {MAX_BREAKPOINTS:e})",
                dwell.text, d.text
            ),
        );
        return false;
    }
    true
}

/// A CSV profile whose times all lie outside the scene `[0, duration]` is an error: the scene
/// would only ever see its first or last value.
fn inside_scene(ctx: &mut Ctx, table: Table, duration: Option<&Quantity>) -> Option<Table> {
    let (Some(&first), Some(&last)) = (table.t_s.first(), table.t_s.last()) else {
        return Some(table);
    };
    let end = duration.map_or(f64::INFINITY, |d| d.si);
    if last < 0.0 || first > end {
        ctx.error(
            table.span.clone(),
            format!(
                "the profile `{}` covers {first} s to {last} s, entirely outside the scene \
                 (0 s to {end} s)",
                table.file
            ),
        )
        .add_help("check the CSV's time column and `time_unit`");
        return None;
    }
    Some(table)
}

/// A non-empty YAML list, each item read by `item` (with its path `path[i]`). Every item is
/// read, so all their errors are reported; None if the list or any item is wrong.
fn list<T>(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    expected: &str,
    mut item: impl FnMut(&mut Ctx, &Node, &str) -> Option<T>,
) -> Option<Vec<T>> {
    let Kind::Seq(items) = &node.kind else {
        ctx.wrong_type(node, path, expected);
        return None;
    };
    if items.is_empty() {
        ctx.error(node.span.clone(), format!("`{path}` is empty"));
        return None;
    }
    let mut out = Vec::new();
    let mut ok = true;
    for (i, it) in items.iter().enumerate() {
        match item(ctx, it, &format!("{path}[{i}]")) {
            Some(v) => out.push(v),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

fn quantity_list(ctx: &mut Ctx, node: &Node, path: &str, ex: &Expect) -> Option<Vec<Quantity>> {
    let expected = format!("a list like `[{}]`", ex.example);
    list(ctx, node, path, &expected, |ctx, it, p| {
        quantity(ctx, it, p, ex)
    })
}

fn sine_components(ctx: &mut Ctx, node: &Node, path: &str) -> Option<Vec<SineComponent>> {
    let expected = "a list of `{amplitude, frequency, phase}`";
    list(ctx, node, path, expected, |ctx, it, p| {
        let keys = ["amplitude", "frequency", "phase"];
        let f = Fields::read(ctx, it, p, it.span.clone(), &keys)?;
        let a = req_quantity(ctx, &f, "amplitude", AMPLITUDE.example, &AMPLITUDE);
        let fr = req_quantity(ctx, &f, "frequency", FREQUENCY.example, &FREQUENCY);
        let ph = match f.opt("phase") {
            Some(n) => quantity(ctx, n, &f.child("phase"), &PHASE),
            None => Some(Quantity::default_value(0.0)),
        };
        Some(SineComponent {
            amplitude: a?,
            frequency: fr?,
            phase: ph?,
        })
    })
}

fn ambient_profile(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    sc: &mut Scope,
) -> Option<AmbientProfile> {
    let duration = sc.duration;
    if !matches!(node.kind, Kind::Map(_)) {
        return quantity(ctx, node, path, &TEMP).map(AmbientProfile::Constant);
    }
    let kinds = ["constant", "ramp", "soak_cycle", "csv"];
    let (k, v) = one_of(ctx, node, path, sc.owner.clone(), &kinds)?;
    let sub = format!("{path}.{}", k.key_text());
    match k.key_text().as_str() {
        "constant" => quantity(ctx, v, &sub, &TEMP).map(AmbientProfile::Constant),
        "ramp" => ramp(ctx, v, &sub, k.span.clone()),
        "soak_cycle" => soak_cycle(ctx, v, &sub, k.span.clone(), duration),
        "csv" => sc
            .csv(ctx, v, &sub, k.span.clone(), &TEMP)
            .map(AmbientProfile::Table),
        _ => None,
    }
}

fn ramp(ctx: &mut Ctx, node: &Node, path: &str, owner: Range<usize>) -> Option<AmbientProfile> {
    let keys = ["from", "to", "rate", "over", "start"];
    let f = Fields::read(ctx, node, path, owner.clone(), &keys)?;
    let from = req_quantity(ctx, &f, "from", "15 degC", &TEMP);
    let to = req_quantity(ctx, &f, "to", "35 degC", &TEMP);
    let start = match f.opt("start") {
        Some(n) => quantity(ctx, n, &f.child("start"), &TIME),
        None => Some(Quantity::default_value(0.0)),
    };
    let rate = f
        .opt("rate")
        .map(|n| quantity(ctx, n, &f.child("rate"), &TEMP_RATE));
    let over = f.opt("over").map(|n| {
        quantity(
            ctx,
            n,
            &f.child("over"),
            &Expect::new("ramp time", "s", "2 h", Sign::Pos),
        )
    });
    let (from, to, start) = (from?, to?, start?);
    let over = match (rate, over) {
        (Some(_), Some(_)) => {
            ctx.error(owner, format!("`{path}` takes `rate` or `over`, not both"));
            return None;
        }
        (None, None) => {
            ctx.error(
                owner,
                format!("`{path}` needs `rate` (e.g. `1 K/min`) or `over` (e.g. `2 h`)"),
            );
            return None;
        }
        (None, Some(over)) => over?,
        (Some(rate), None) => {
            let rate = rate?;
            let dt = to.si - from.si;
            if rate.si == 0.0 || dt == 0.0 {
                ctx.error(
                    rate.span.clone(),
                    format!("`{path}`: a ramp needs a non-zero rate and `from` ≠ `to`"),
                );
                return None;
            }
            if rate.si.signum() != dt.signum() {
                ctx.error(
                    rate.span.clone(),
                    format!(
                        "`{path}`: rate `{}` goes the wrong way from `{}` to `{}`",
                        rate.text, from.text, to.text
                    ),
                )
                .add_help("give the rate's magnitude, or flip its sign");
                return None;
            }
            Quantity {
                si: dt / rate.si,
                span: rate.span.clone(),
                text: format!("({} - {}) / {}", to.text, from.text, rate.text),
            }
        }
    };
    Some(AmbientProfile::Ramp {
        from,
        to,
        start,
        over,
    })
}

fn soak_cycle(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    owner: Range<usize>,
    duration: Option<&Quantity>,
) -> Option<AmbientProfile> {
    let keys = ["low", "high", "soak", "ramps", "start"];
    let f = Fields::read(ctx, node, path, owner.clone(), &keys)?;
    let low = req_quantity(ctx, &f, "low", "-40 degC", &TEMP);
    let high = req_quantity(ctx, &f, "high", "60 degC", &TEMP);
    let soak = req_quantity(ctx, &f, "soak", SOAK.example, &SOAK);
    let ramps = f
        .req(ctx, "ramps", "[1 K/min, -1 K/min, 2 K/min, -2 K/min]")
        .and_then(|n| quantity_list(ctx, n, &f.child("ramps"), &TEMP_RATE));
    let start = match f.opt("start") {
        None => Some(None),
        Some(n) => match &n.kind {
            Kind::Str(s) if s == "low" || s == "high" => Some(Some((s == "high", n.span.clone()))),
            _ => {
                ctx.wrong_type(n, &f.child("start"), "`low` or `high`");
                None
            }
        },
    };
    let (low, high, soak, ramps, start) = (low?, high?, soak?, ramps?, start?);
    if low.si >= high.si {
        let msg = format!(
            "`{path}`: `high` ({}) must be above `low` ({})",
            high.text, low.text
        );
        ctx.error(high.span.clone(), msg)
            .label(low.span.clone(), "low");
        return None;
    }
    let mut ok = true;
    // From the low soak the next ramp rises, so the rates' signs must alternate +, -, +, ...
    let first_up = ramps[0].si > 0.0;
    for (i, r) in ramps.iter().enumerate() {
        let want_up = first_up == (i % 2 == 0);
        if r.si == 0.0 || (r.si > 0.0) != want_up {
            let d = ctx.error(
                r.span.clone(),
                format!(
                    "`{path}.ramps[{i}]` must be {} (ramps alternate between the extremes), found `{}`",
                    if want_up { "positive" } else { "negative" },
                    r.text
                ),
            );
            d.add_help("e.g. `[1 K/min, -1 K/min, 2 K/min, -2 K/min]`");
            ok = false;
        }
    }
    if ramps.len() % 2 == 1 && ramps.len() > 1 {
        ctx.error(
            ramps[ramps.len() - 1].span.clone(),
            format!("`{path}.ramps` has an odd number of ramps; the cycle could not repeat"),
        )
        .add_help("give rising and falling ramps in pairs");
        ok = false;
    }
    if let Some((starts_high, span)) = start
        && starts_high == first_up
    {
        ctx.error(
            span,
            format!(
                "`{path}` starts at `{}` but the first ramp `{}` goes {}",
                if starts_high { "high" } else { "low" },
                ramps[0].text,
                if first_up { "up" } else { "down" }
            ),
        );
        ok = false;
    }
    if let (true, Some(d)) = (ok, duration) {
        let span_k = high.si - low.si;
        let cycle: f64 = ramps.iter().map(|r| soak.si + span_k / r.si.abs()).sum();
        let n = (d.si / cycle).ceil() * ramps.len() as f64 * 2.0;
        if n > MAX_BREAKPOINTS {
            ctx.error(
                soak.span.clone(),
                format!(
                    "`{path}` lowers to {n:e} breakpoints over {}; too many",
                    d.text
                ),
            );
            ok = false;
        }
    }
    ok.then_some(AmbientProfile::SoakCycle {
        low,
        high,
        soak,
        ramps,
    })
}

/// What a profile parser needs besides its node and path: the key's span (for errors), where
/// CSV files resolve, the scene's duration and the files read so far.
struct Scope<'a> {
    owner: Range<usize>,
    base_dir: &'a Path,
    duration: Option<&'a Quantity>,
    read: &'a mut Vec<PathBuf>,
}

impl Scope<'_> {
    /// A `csv:` profile: the table, read and checked to overlap the scene.
    fn csv(
        &mut self,
        ctx: &mut Ctx,
        node: &Node,
        path: &str,
        owner: Range<usize>,
        ex: &Expect,
    ) -> Option<Table> {
        read_table(ctx, node, path, owner, self.base_dir, ex, self.read)
            .and_then(|t| inside_scene(ctx, t, self.duration))
    }
}

/// A profile parser: (ctx, node, path, scope).
type ProfileParser<T> = fn(&mut Ctx, &Node, &str, &mut Scope) -> Option<T>;

/// The profile `key` of a scene through `parse`, or `default()` when absent or null.
fn profile<T>(
    ctx: &mut Ctx,
    f: &Fields,
    key: &str,
    (base_dir, duration): (&Path, Option<&Quantity>),
    read: &mut Vec<PathBuf>,
    parse: ProfileParser<T>,
    default: impl FnOnce() -> T,
) -> Option<T> {
    match f.get(key) {
        Some((k, n)) if n.kind != Kind::Null => {
            let mut sc = Scope {
                owner: k.span.clone(),
                base_dir,
                duration,
                read,
            };
            parse(ctx, n, &f.child(key), &mut sc)
        }
        _ => Some(default()),
    }
}

/// The required quantity `key` of a mapping (`example` shown when it is missing).
fn req_quantity(
    ctx: &mut Ctx,
    f: &Fields,
    key: &str,
    example: &str,
    ex: &Expect,
) -> Option<Quantity> {
    f.req(ctx, key, example)
        .and_then(|n| quantity(ctx, n, &f.child(key), ex))
}
