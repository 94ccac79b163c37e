//! Which components enter the model: stepwise selection on the BIC (forward: add the
//! component that lowers it most, each candidate's shape parameters searched on a grid and
//! then refined; backward: drop any component whose removal lowers it), and the refinement of
//! the shape parameters of a chosen structure (golden-section on ln Tc, neighbour steps on the
//! bias-instability window).

use std::vec::Vec;

use super::basis::{Comp, Ctx, supported};
use super::fit::{Data, Fit, fit};

/// Structures kept per size in the beam search.
const BEAM: usize = 4;
/// At most this many Gauss–Markov components.
pub const MAX_GM: usize = 3;
/// Grid density of the correlation times tried: points per octave (the refinement then
/// searches ± one step by golden section).
const PER_OCTAVE: f64 = 1.0;
/// Octaves between the bias-instability window ends tried (quarter-octave refinement follows).
const WINDOW_STEP: usize = 2;

/// Least quality f0·Tc of a narrow-band component.
const MIN_Q: f64 = 4.0;

/// The τ range a grid spans.
#[derive(Debug, Clone, Copy)]
pub struct Span {
    /// Smallest τ of the data, s.
    pub lo: f64,
    /// Largest τ of the data, s.
    pub hi: f64,
}

fn log_grid(a: f64, b: f64) -> Vec<f64> {
    let n = ((b / a).log2() * PER_OCTAVE).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| a * 2f64.powf(i as f64 / PER_OCTAVE))
        .collect()
}

/// Correlation times worth trying: a GM with Tc far outside the data acts like N or K.
fn tc_grid(ctx: &Ctx, span: Span) -> Vec<f64> {
    let lo = match ctx.dt {
        Some(dt) => (span.lo / 8.0).max(dt / 4.0),
        None => span.lo / 8.0,
    };
    log_grid(lo, span.hi * 4.0)
}

/// Narrow-band shapes worth trying (f0, Tc): f0 by octaves down from Nyquist (or from
/// 1/(2τ_lo) without a sample interval) while its AVAR bump (τ ≈ 0.37/f0) stays within the
/// first five octaves; quality f0·Tc from 1 to 64. Below f0·Tc = 1 the line is wider than
/// its centre frequency, a low-pass shape the Gauss–Markov terms already cover: allowing it
/// lets the term stand in for N on white noise.
fn nb_grid(ctx: &Ctx, span: Span) -> Vec<(f64, f64)> {
    let top = ctx.dt.map_or(0.5 / span.lo, |dt| 0.5 / dt);
    let mut out = Vec::new();
    let mut f0 = top;
    while f0 >= 1.0 / (32.0 * span.lo) {
        for q in [MIN_Q, 16.0, 64.0, 256.0] {
            out.push((f0, q / f0));
        }
        f0 /= 2.0;
    }
    out
}

/// Bias-instability windows worth trying: lo < hi, both on the τ grid, at least an octave wide.
fn window_grid(span: Span) -> Vec<(f64, f64)> {
    // Coarse ends: the refinement moves them by quarter octaves.
    let ends: Vec<f64> = log_grid(span.lo / 2.0, span.hi * 2.0)
        .into_iter()
        .step_by(WINDOW_STEP)
        .collect();
    let mut out = Vec::new();
    for (i, &a) in ends.iter().enumerate() {
        for &b in ends.iter().skip(i + 1) {
            out.push((a, b));
        }
    }
    out
}

/// Best fit with `comps` plus one component of the kind `proto`, its shape on the grid.
fn best_with(ctx: &Ctx, d: &Data, span: Span, comps: &[Comp], proto: Comp) -> Option<Fit> {
    let shapes: Vec<Comp> = match proto {
        Comp::Gm(_) => tc_grid(ctx, span).into_iter().map(Comp::Gm).collect(),
        Comp::Qf(_) => tc_grid(ctx, span).into_iter().map(Comp::Qf).collect(),
        Comp::Nb(..) => nb_grid(ctx, span)
            .into_iter()
            .map(|(f0, tc)| Comp::Nb(f0, tc))
            .collect(),
        Comp::B(Some(_)) => window_grid(span)
            .into_iter()
            .map(|w| Comp::B(Some(w)))
            .collect(),
        c => vec![c],
    };
    shapes
        .into_iter()
        .map(|c| {
            let mut v = comps.to_vec();
            v.push(c);
            fit(ctx, d, &v)
        })
        .filter(|f| f.chi2.is_finite())
        .min_by(|a, b| a.chi2.total_cmp(&b.chi2))
}

/// Refine every shape parameter of `f` by coordinate descent (two sweeps).
pub fn refine(ctx: &Ctx, d: &Data, f: Fit) -> Fit {
    let mut best = f;
    for _ in 0..2 {
        for j in 0..best.comps.len() {
            match best.comps[j] {
                Comp::Gm(tc) => best = golden(ctx, d, best, j, tc, STEP, &Comp::Gm),
                Comp::Qf(tc) => best = golden(ctx, d, best, j, tc, STEP, &Comp::Qf),
                Comp::Nb(f0, tc) => {
                    // Beyond a few record lengths a line is as narrow as the data resolve.
                    let longest = 4.0 * d.tau.iter().copied().fold(0.0, f64::max);
                    let nb_tc = move |t: f64| Comp::Nb(f0, t.min(longest).max(MIN_Q / f0));
                    best = golden(ctx, d, best, j, tc, 2.0 * STEP, &nb_tc);
                    let Comp::Nb(_, tc) = best.comps[j] else {
                        continue;
                    };
                    // Above Nyquist a line shows at its alias: the search stays below.
                    let top = ctx.dt.map_or(f64::INFINITY, |dt| 0.5 / dt);
                    let nb_f0 = move |f: f64| Comp::Nb(f.min(top).max(MIN_Q / tc), tc);
                    best = golden(ctx, d, best, j, f0, core::f64::consts::LN_2, &nb_f0);
                }
                Comp::B(Some(w)) => best = step_window(ctx, d, best, j, w),
                _ => {}
            }
        }
    }
    best
}

fn with(ctx: &Ctx, d: &Data, f: &Fit, j: usize, c: Comp) -> Fit {
    let mut comps = f.comps.clone();
    comps[j] = c;
    fit(ctx, d, &comps)
}

/// One step of the correlation-time grid, in ln Tc.
const STEP: f64 = core::f64::consts::LN_2 / PER_OCTAVE;

/// Golden-section search of the logarithm of one shape parameter of component `j` within
/// ± `h` of `x0` (the grid already bracketed it).
fn golden(
    ctx: &Ctx,
    d: &Data,
    f: Fit,
    j: usize,
    x0: f64,
    h: f64,
    make: &dyn Fn(f64) -> Comp,
) -> Fit {
    let r = 0.618_033_988_749_895;
    let (mut a, mut b) = (x0.ln() - h, x0.ln() + h);
    let eval = |x: f64| with(ctx, d, &f, j, make(x.exp()));
    let mut x1 = b - r * (b - a);
    let mut x2 = a + r * (b - a);
    let mut f1 = eval(x1);
    let mut f2 = eval(x2);
    for _ in 0..14 {
        if f1.chi2 < f2.chi2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - r * (b - a);
            f1 = eval(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (b - a);
            f2 = eval(x2);
        }
    }
    let g = if f1.chi2 < f2.chi2 { f1 } else { f2 };
    if g.chi2 < f.chi2 { g } else { f }
}

/// Move either end of the window by factors of 2^(±1/4) while χ² falls, the ends kept
/// within two octaves of the data (beyond, an end changes nothing the data can see).
fn step_window(ctx: &Ctx, d: &Data, f: Fit, j: usize, w: (f64, f64)) -> Fit {
    let lo = d.tau.iter().copied().fold(f64::INFINITY, f64::min) / 4.0;
    let hi = d.tau.iter().copied().fold(0.0, f64::max) * 4.0;
    let mut best = f;
    let mut w = w;
    let s = 2f64.powf(0.25);
    for _ in 0..40 {
        let cands = [
            (w.0 * s, w.1),
            (w.0 / s, w.1),
            (w.0, w.1 * s),
            (w.0, w.1 / s),
        ];
        let mut improved = false;
        for c in cands {
            if !(c.1 > 2.0 * c.0 && c.0 >= lo && c.1 <= hi) {
                continue;
            }
            let g = with(ctx, d, &best, j, Comp::B(Some(c)));
            if g.chi2 < best.chi2 - 1e-9 {
                best = g;
                w = c;
                improved = true;
            }
        }
        if !improved {
            break;
        }
    }
    best
}

/// Stepwise BIC selection from the empty model: the greedy path and a beam search, each with
/// and without the narrow-band candidate, the lowest BIC of the four (the beam's few
/// survivors can crowd out the greedy path's branch, and narrow-band structures can crowd
/// out the beam: without that path a curve the NB term does not help could end worse).
pub fn select(ctx: &Ctx, d: &Data, span: Span) -> Fit {
    let n = d.len();
    let mut best = select_beam(ctx, d, span, 1, false);
    for (width, narrow) in [(BEAM, false), (1, true), (BEAM, true)] {
        let f = select_beam(ctx, d, span, width, narrow);
        if f.bic(n) < best.bic(n) {
            best = f;
        }
    }
    best
}

fn select_beam(ctx: &Ctx, d: &Data, span: Span, width: usize, narrow: bool) -> Fit {
    let n = d.len();
    let all = [
        Comp::Q,
        Comp::N,
        Comp::B(None),
        Comp::B(Some((1.0, 2.0))),
        Comp::K,
        Comp::R,
        Comp::Gm(1.0),
        Comp::Qf(1.0),
        Comp::Nb(1.0, 1.0),
    ];
    let protos = if narrow {
        &all[..]
    } else {
        &all[..all.len() - 1]
    };
    let empty = Fit {
        comps: Vec::new(),
        theta: Vec::new(),
        chi2: f64::INFINITY,
        scale: 1.0,
    };
    // Beam search: the greedy path alone stalls in local optima on real curves (a term that
    // only pays once a second one is in); the BEAM best structures of each size go on.
    let mut beam = vec![empty.clone()];
    let mut cur = empty;
    let mut cur_bic = f64::INFINITY;
    loop {
        let mut next: Vec<Fit> = Vec::new();
        for base in &beam {
            for &p in protos {
                let count = base.comps.iter().filter(|c| c.same_kind(&p)).count();
                let limit = if matches!(p, Comp::Gm(_)) { MAX_GM } else { 1 };
                // Low-passed angle noise replaces Q, it does not add to it.
                let clash = matches!(p, Comp::Qf(_)) && base.comps.contains(&Comp::Q)
                    || p == Comp::Q && base.comps.iter().any(|c| matches!(c, Comp::Qf(_)));
                if clash
                    || count >= limit
                    || !supported(ctx, &p)
                    || base.params() + 1 + p.shape_params() >= n
                {
                    continue;
                }
                if let Some(f) = best_with(ctx, d, span, &base.comps, p) {
                    next.push(f);
                }
            }
        }
        next.sort_by(|a, b| a.bic(n).total_cmp(&b.bic(n)));
        let mut kept: Vec<Fit> = Vec::new();
        for f in next {
            if kept.len() == width {
                break;
            }
            let f = refine(ctx, d, f);
            if !kept.iter().any(|k| same_structure(k, &f)) {
                kept.push(f);
            }
        }
        kept.sort_by(|a, b| a.bic(n).total_cmp(&b.bic(n)));
        let Some(top) = kept.first() else { break };
        if top.bic(n) < cur_bic {
            cur_bic = top.bic(n);
            cur = top.clone();
        } else if kept
            .iter()
            .all(|k| k.bic(n) > cur_bic + 2.0 * (n as f64).ln())
        {
            // Two more parameters could not pay for themselves from here: stop.
            break;
        }
        beam = kept;
    }
    // Backward: drop components (also those fitted to θ = 0) while that lowers the BIC.
    loop {
        let mut improved = false;
        for j in 0..cur.comps.len() {
            let mut comps = cur.comps.clone();
            comps.remove(j);
            if comps.is_empty() {
                continue;
            }
            // Shapes kept as they are: a refinement here would cost more than it changes.
            let g = fit(ctx, d, &comps);
            if g.bic(n) < cur_bic || cur.theta[j] <= 0.0 && g.chi2 <= cur.chi2 + 1e-9 {
                cur_bic = g.bic(n);
                cur = g;
                improved = true;
                break;
            }
        }
        if !improved {
            break;
        }
    }
    refine(ctx, d, cur)
}

/// The same multiset of component kinds (shapes may differ).
fn same_structure(a: &Fit, b: &Fit) -> bool {
    let key = |f: &Fit| {
        let mut k: Vec<u8> = f
            .comps
            .iter()
            .map(|c| match c {
                Comp::Q => 0,
                Comp::N => 1,
                Comp::B(_) => 2,
                Comp::K => 3,
                Comp::R => 4,
                Comp::Gm(_) => 5,
                Comp::Qf(_) => 6,
                Comp::Nb(..) => 7,
            })
            .collect();
        k.sort_unstable();
        k
    };
    key(a) == key(b) && (a.chi2 - b.chi2).abs() < 1e-6 * a.chi2.abs().max(1.0)
}

/// Fit a forced list of component kinds (shapes searched on the grid, then refined).
pub fn forced(ctx: &Ctx, d: &Data, span: Span, kinds: &[Comp]) -> Fit {
    let mut comps: Vec<Comp> = Vec::new();
    let mut f = Fit {
        comps: Vec::new(),
        theta: Vec::new(),
        chi2: f64::INFINITY,
        scale: 1.0,
    };
    for &k in kinds {
        if let Some(g) = best_with(ctx, d, span, &comps, k) {
            f = refine(ctx, d, g);
            comps = f.comps.clone();
        }
    }
    f
}
