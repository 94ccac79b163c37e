//! The goodness-of-fit gate and the statuses: χ² and its p-value, the τ span of the largest
//! residuals on a poor fit, standard errors from the log-domain Jacobian (inflated by √χ²ᵣ on
//! a poor fit), and per term identified / upper bound / not identified.

use std::vec::Vec;

use super::basis::{Comp, Ctx};
use super::fit::{Data, Fit, amplitude_covariance, covariance, fit, free_columns, satterthwaite};
use super::{GmTerm, NarrowBand, NoiseFit, POOR_FIT_P, Status, Term};
use crate::math::chi2::chi2_cdf;

/// z of a two-sided 95 % normal interval.
const Z95: f64 = 1.959_963_984_540_054;

/// Curve facts reported beside the fit.
pub struct Summary {
    pub min_dev: f64,
    pub min_tau: f64,
    pub span: (f64, f64),
}

/// A term from θ and its (inflated) standard error; identified only when θ − 1.96 SE > 0.
fn term(a: f64, se: Option<f64>) -> Term {
    let value = a.max(0.0).sqrt();
    let ci95 = match se {
        Some(s) => ((a - Z95 * s).max(0.0).sqrt(), (a.max(0.0) + Z95 * s).sqrt()),
        None => (value, value),
    };
    let status = match se {
        Some(s) if a - Z95 * s > 0.0 => Status::Identified,
        Some(_) => Status::UpperBound,
        None if a > 0.0 => Status::UpperBound,
        None => Status::NotIdentified,
    };
    Term {
        value,
        // d√θ/dθ = 1/(2√θ).
        std_err: se.filter(|_| value > 0.0).map(|s| s / (2.0 * value)),
        ci95,
        status,
        a,
        a_std_err: se,
    }
}

/// The 95 % upper bound of a component the model left out: refit with it, bound θ + 1.96 SE
/// from the local curvature (also when the constrained θ is 0).
fn bound(ctx: &Ctx, d: &Data, f: &Fit, c: Comp, inflate: f64) -> Term {
    let mut comps = f.comps.clone();
    comps.push(c);
    let g = fit(ctx, d, &comps);
    let j = comps.len() - 1;
    match amplitude_covariance(ctx, d, &g) {
        Some((_, cov)) if cov[j][j] > 0.0 => {
            let se = cov[j][j].sqrt() * inflate;
            let hi = (g.theta[j].max(0.0) + Z95 * se).sqrt();
            Term {
                value: 0.0,
                std_err: None,
                ci95: (0.0, hi),
                status: Status::UpperBound,
                a: 0.0,
                a_std_err: None,
            }
        }
        _ => Term::absent(),
    }
}

/// The τ span of the largest residuals: the contiguous run around the worst point whose
/// |z| stays above half the worst.
fn worst_span(tau: &[f64], z: &[f64]) -> (f64, f64) {
    let Some(w) = (0..z.len()).max_by(|&a, &b| z[a].abs().total_cmp(&z[b].abs())) else {
        return (0.0, 0.0);
    };
    let cut = 0.5 * z[w].abs();
    let (mut lo, mut hi) = (w, w);
    while lo > 0 && z[lo - 1].abs() >= cut {
        lo -= 1;
    }
    while hi + 1 < z.len() && z[hi + 1].abs() >= cut {
        hi += 1;
    }
    (tau[lo], tau[hi])
}

/// 95 % interval of a positive shape parameter from the SE of its logarithm.
fn log_ci(x: f64, se_ln: Option<f64>) -> (f64, f64) {
    se_ln.map_or((x, x), |s| ((-Z95 * s).exp() * x, (Z95 * s).exp() * x))
}

/// The full result from the selected fit.
pub fn assemble(ctx: &Ctx, d: &Data, best: Fit, s: Summary) -> NoiseFit {
    let n = d.len();
    let model: Vec<f64> = d.tau.iter().map(|&t| best.model(ctx, t)).collect();
    let residuals: Vec<f64> = (0..n).map(|i| (d.y[i] - model[i].ln()) / d.s[i]).collect();
    // χ² ≈ g·χ²_h (Satterthwaite; g = 1, h = n − p for independent points).
    let (g, dof) = satterthwaite(d, &free_columns(ctx, d, &best));
    let chi2_red = if dof > 0.0 {
        best.chi2 / (g * dof)
    } else {
        f64::NAN
    };
    let p_value = if dof > 0.0 {
        1.0 - chi2_cdf(dof, best.chi2 / g)
    } else {
        f64::NAN
    };
    let poor = p_value < POOR_FIT_P;
    let inflate = if poor { chi2_red.sqrt() } else { 1.0 };
    let cov = covariance(ctx, d, &best);
    let se_of = |j: usize, shape: u8| -> Option<f64> {
        let (labels, c) = cov.as_ref()?;
        let k = labels.iter().position(|&l| l == (j, shape))?;
        (c[k][k] > 0.0).then(|| c[k][k].sqrt() * inflate)
    };
    let mut out = NoiseFit {
        kind: ctx.kind,
        q: Term::absent(),
        n: Term::absent(),
        b: Term::absent(),
        b_window: None,
        q_filter: None,
        k: Term::absent(),
        r: Term::absent(),
        gm: Vec::new(),
        nb: None,
        min_dev: s.min_dev,
        min_tau: s.min_tau,
        b_from_min: s.min_dev / super::FLOOR_FACTOR,
        points: n,
        tau_range: s.span,
        chi2: best.chi2,
        dof,
        chi2_red,
        p_value,
        poor_fit: poor.then(|| worst_span(&d.tau, &residuals)),
        se_inflation: inflate,
        bic: best.bic(n),
        dt: ctx.dt,
        residuals,
    };
    let mut have = [false; 5];
    for (j, c) in best.comps.iter().enumerate() {
        let t = term(best.theta[j], se_of(j, 0));
        match *c {
            Comp::Q => (out.q, have[0]) = (t, true),
            Comp::Qf(tc) => {
                (out.q, have[0]) = (t, true);
                out.q_filter = Some(tc);
            }
            Comp::N => (out.n, have[1]) = (t, true),
            Comp::B(w) => {
                (out.b, have[2]) = (t, true);
                out.b_window = w;
            }
            Comp::K => (out.k, have[3]) = (t, true),
            Comp::R => (out.r, have[4]) = (t, true),
            Comp::Nb(f0, tc) if best.theta[j] > 0.0 => {
                out.nb = Some(NarrowBand {
                    sigma: t,
                    f0,
                    f0_ci95: log_ci(f0, se_of(j, 2)),
                    tc,
                    tc_ci95: log_ci(tc, se_of(j, 1)),
                });
            }
            Comp::Nb(..) => {}
            Comp::Gm(tc) => {
                if best.theta[j] > 0.0 {
                    let tc_ci95 = log_ci(tc, se_of(j, 1));
                    out.gm.push(GmTerm {
                        sigma: t,
                        tc,
                        tc_ci95,
                    });
                }
            }
        }
    }
    out.gm.sort_by(|a, b| a.tc.total_cmp(&b.tc));
    let absent = [Comp::Q, Comp::N, Comp::B(None), Comp::K, Comp::R];
    for (i, c) in absent.into_iter().enumerate() {
        if have[i] || !super::basis::supported(ctx, &c) {
            continue;
        }
        let t = bound(ctx, d, &best, c, inflate);
        match i {
            0 => out.q = t,
            1 => out.n = t,
            2 => out.b = t,
            3 => out.k = t,
            _ => out.r = t,
        }
    }
    out
}
