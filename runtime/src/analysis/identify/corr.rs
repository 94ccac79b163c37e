//! The correlation between Allan-type variance estimates at different τ implied by a noise
//! model: the fit's χ² uses it, so that points that share most of their
//! differences (RRW's long octaves, a Gauss–Markov bump) do not count as independent.
//!
//! For a Gaussian process whose angle x has a generalised covariance K (one that second
//! differences see as a covariance: −N²|h|/2 for ARW, K²|h|³/12 for RRW, Q²δ(h) for white
//! angle, −σ²Tc(|h| + Tc·expm1(−|h|/Tc)) for a rate Gauss–Markov), the differences
//! d_m(t) = Σ_a w_a x(t + a m) of two strides m, p have
//! c(L) = Cov(d_m(t), d_p(t − L)) = Σ_ab w_a w_b K(L + a m − b p), and by Isserlis
//! Cov(Σ_t d_m², Σ_s d_p²) = 2 Σ_L n(L) c(L)², n(L) the number of (t, s) pairs at lag L.
//! Only the correlation is taken from here; each point's own variance stays the exact
//! log-χ² variance of its EDF. The overlapping estimator's formula is used for every kind
//! (ADEV's non-overlapping and TOTDEV's reflected sums are close enough for weights).

use std::vec;
use std::vec::Vec;

use super::basis::{B_SECTIONS_PER_DECADE, Comp};
use crate::analysis::estimators::Kind;
use crate::model::{bi_correlation_times, bi_section_sigma};

/// Gauss–Legendre nodes and weights on [−1, 1], 8 points (exact for degree 15).
const GL_X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_2,
];
const GL_W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];
/// Lags summed one by one when the overlap region is at most this long.
const EXACT_CORE: f64 = 256.0;

/// The generalised covariance of the angle, per component kind, with lags in samples.
#[derive(Debug, Clone, Copy)]
enum Kern {
    /// Q² at lag 0.
    White(f64),
    /// −c|h| (ARW: c = N²·dt/2).
    Abs(f64),
    /// c|h|³ (RRW: c = K²·dt³/12).
    Cube(f64),
    /// Rate Gauss–Markov: −v·T(|h| + T·expm1(−|h|/T)), v = σ²dt², T = Tc/dt.
    Gm(f64, f64),
    /// Stationary AR(1) angle: v·e^(−|h|/T).
    Ar(f64, f64),
}

impl Kern {
    fn at(&self, h: f64) -> f64 {
        let a = h.abs();
        match *self {
            Kern::White(v) => {
                if a < 0.5 {
                    v
                } else {
                    0.0
                }
            }
            Kern::Abs(c) => -c * a,
            Kern::Cube(c) => c * a * a * a,
            Kern::Gm(v, t) => -v * t * (a + t * libm::expm1(-a / t)),
            Kern::Ar(v, t) => v * (-a / t).exp(),
        }
    }

    /// The part that survives the differences where every lag has one sign (the tails):
    /// the exponential alone (linear and constant parts are annihilated).
    fn tail(&self, h: f64) -> f64 {
        match *self {
            Kern::Gm(v, t) => -v * t * t * (-h.abs() / t).exp(),
            Kern::Ar(v, t) => v * (-h.abs() / t).exp(),
            _ => 0.0,
        }
    }

    fn decay(&self) -> Option<f64> {
        match *self {
            Kern::Gm(_, t) | Kern::Ar(_, t) => Some(t),
            _ => None,
        }
    }
}

fn kernels(comps: &[(Comp, f64)], dt: f64, span: (f64, f64)) -> Vec<Kern> {
    let mut out = Vec::new();
    let gm_sections = |b2: f64, lo: f64, hi: f64, out: &mut Vec<Kern>| {
        let s = bi_section_sigma(b2.sqrt(), B_SECTIONS_PER_DECADE);
        if let Ok(tcs) = bi_correlation_times(lo, hi, B_SECTIONS_PER_DECADE) {
            out.extend(tcs.iter().map(|&tc| Kern::Gm(s * s * dt * dt, tc / dt)));
        }
    };
    for &(c, a) in comps {
        if !(a > 0.0) {
            continue;
        }
        match c {
            Comp::Q => out.push(Kern::White(a)),
            Comp::Qf(tc) => out.push(Kern::Ar(a, tc / dt)),
            Comp::N => out.push(Kern::Abs(a * dt / 2.0)),
            Comp::K => out.push(Kern::Cube(a * dt * dt * dt / 12.0)),
            Comp::Gm(tc) => out.push(Kern::Gm(a * dt * dt, tc / dt)),
            Comp::B(Some((lo, hi))) => gm_sections(a, lo, hi, &mut out),
            // The flat floor as the generator's sections over the data's τ span.
            Comp::B(None) => gm_sections(a, span.0 / 4.0, span.1 * 4.0, &mut out),
            // A deterministic ramp adds no randomness. The narrow-band term is left out of the
            // correlation: its oscillating tails have no real-exponential closed form here, and
            // only the weights between the few first octaves it dominates change.
            Comp::R | Comp::Nb(..) => {}
        }
    }
    out
}

/// One stride pair: the difference weights, strides m, p and sample counts Mm, Mp.
struct Pair<'a> {
    w: &'a [f64],
    m: f64,
    p: f64,
    mm: f64,
    mp: f64,
    ks: &'a [Kern],
    /// Overlap lengths up to this are summed lag by lag.
    exact: f64,
}

impl Pair<'_> {
    /// Number of (t, s) with t − s = L, 0 ≤ t < Mm, 0 ≤ s < Mp.
    fn count(&self, l: f64) -> f64 {
        ((self.mm).min(self.mp + l) - l.max(0.0)).max(0.0)
    }

    fn c(&self, l: f64, tail: bool, skip_white: bool) -> f64 {
        let mut s = 0.0;
        for (a, wa) in self.w.iter().enumerate() {
            for (b, wb) in self.w.iter().enumerate() {
                let h = l + a as f64 * self.m - b as f64 * self.p;
                let k: f64 = self
                    .ks
                    .iter()
                    .filter(|k| !(skip_white && matches!(k, Kern::White(_))))
                    .map(|k| if tail { k.tail(h) } else { k.at(h) })
                    .sum();
                s += wa * wb * k;
            }
        }
        s
    }

    fn gl(&self, a: f64, b: f64, tail: bool, skip_white: bool) -> f64 {
        if !(b > a) {
            return 0.0;
        }
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let f = |l: f64| self.count(l) * self.c(l, tail, skip_white).powi(2);
        half * GL_X
            .iter()
            .zip(&GL_W)
            .map(|(x, w)| w * (f(mid - half * x) + f(mid + half * x)))
            .sum::<f64>()
    }

    /// Σ_L n(L) c(L)² over the lags where the two differences overlap: [−span_m, span_p].
    fn core(&self) -> f64 {
        let order = (self.w.len() - 1) as f64;
        let (lo, hi) = (-order * self.m, order * self.p);
        if hi - lo <= self.exact {
            let mut s = 0.0;
            let mut l = lo;
            while l <= hi + 0.5 {
                s += self.count(l) * self.c(l, false, false).powi(2);
                l += 1.0;
            }
            return s;
        }
        // Long strides: Gauss–Legendre between the kinks, white angle noise at its lags.
        let mut cuts = vec![lo - 0.5, hi + 0.5, 0.0, self.mm - self.mp];
        for a in 0..self.w.len() {
            for b in 0..self.w.len() {
                cuts.push(b as f64 * self.p - a as f64 * self.m);
            }
        }
        let mut s = segments(cuts, lo - 0.5, hi + 0.5)
            .windows(2)
            .map(|x| self.gl(x[0], x[1], false, true))
            .sum::<f64>();
        let mut lags: Vec<f64> = Vec::new();
        for a in 0..self.w.len() {
            for b in 0..self.w.len() {
                let l = b as f64 * self.p - a as f64 * self.m;
                if !lags.contains(&l) {
                    lags.push(l);
                }
            }
        }
        for l in lags {
            let all = self.c(l, false, false);
            let rest = self.c(l, false, true);
            s += self.count(l) * (all * all - rest * rest);
        }
        s
    }

    /// The tails beyond the overlap, where only the exponential kernels reach: there
    /// c(L0 + x) = Σ_k G_k e^(−x/T_k) and n is linear in pieces, so the sum is closed-form
    /// (as an integral over x ∈ [½, X + ½], the lags' midpoint rule).
    fn tails(&self) -> f64 {
        let order = (self.w.len() - 1) as f64;
        let mut s = 0.0;
        // Positive lags: L = order·p + x, n = min(Mm − L, Mp); negative: L = −(order·m + x),
        // n = min(Mp + L, Mm).
        for (l0, near, far, sign) in [
            (order * self.p, self.mp, self.mm, 1.0),
            (order * self.m, self.mm, self.mp, -1.0),
        ] {
            let x_end = far - l0 - 1.0;
            if !(x_end >= 1.0) {
                continue;
            }
            let g: Vec<(f64, f64)> = self
                .ks
                .iter()
                .filter_map(|k| {
                    let t = k.decay()?;
                    let mut sum = 0.0;
                    for (a, wa) in self.w.iter().enumerate() {
                        for (b, wb) in self.w.iter().enumerate() {
                            let (a, b) = (a as f64, b as f64);
                            let h = if sign > 0.0 {
                                l0 + a * self.m - b * self.p
                            } else {
                                l0 - a * self.m + b * self.p
                            };
                            sum += wa * wb * k.tail(h);
                        }
                    }
                    Some((sum, 1.0 / t))
                })
                .collect();
            // n(x) = min(far − l0 − x, near): constant up to the kink, then falling.
            let kink = (far - l0 - near).clamp(0.5, x_end + 0.5);
            for (gk, lk) in &g {
                for (gl, ll) in &g {
                    let lam = lk + ll;
                    s += gk
                        * gl
                        * (linear_exp(near, 0.0, lam, 0.5, kink)
                            + linear_exp(far - l0, -1.0, lam, kink, x_end + 0.5));
                }
            }
        }
        s
    }
}

/// ∫_a^b (α + βx) e^(−λx) dx, stable as λ → 0.
fn linear_exp(alpha: f64, beta: f64, lam: f64, a: f64, b: f64) -> f64 {
    let d = b - a;
    if !(d > 0.0) {
        return 0.0;
    }
    let z = lam * d;
    // ∫_0^d e^(−λy) dy and ∫_0^d y e^(−λy) dy.
    let (i0, i1) = if z < 1e-4 {
        (
            d * (1.0 - z / 2.0 + z * z / 6.0),
            d * d * (0.5 - z / 3.0 + z * z / 8.0),
        )
    } else {
        let i0 = -libm::expm1(-z) / lam;
        (i0, (i0 - d * (-z).exp()) / lam)
    };
    (-lam * a).exp() * ((alpha + beta * a) * i0 + beta * i1)
}

/// Sorted, deduplicated cut points inside [lo, hi].
fn segments(mut cuts: Vec<f64>, lo: f64, hi: f64) -> Vec<f64> {
    cuts.retain(|c| *c >= lo && *c <= hi);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    cuts
}

/// The model-implied correlation matrix of the variance estimates at `taus` (s) from a
/// record of `samples` samples at interval `dt`; None when it cannot be formed (then the fit
/// stays diagonal).
pub fn correlation(
    kind: Kind,
    comps: &[(Comp, f64)],
    taus: &[f64],
    samples: usize,
    dt: f64,
) -> Option<Vec<Vec<f64>>> {
    correlation_at(kind, comps, taus, samples, dt, EXACT_CORE)
}

fn correlation_at(
    kind: Kind,
    comps: &[(Comp, f64)],
    taus: &[f64],
    samples: usize,
    dt: f64,
    exact: f64,
) -> Option<Vec<Vec<f64>>> {
    let w: &[f64] = match kind {
        Kind::Ohdev => &[1.0, -3.0, 3.0, -1.0],
        _ => &[1.0, -2.0, 1.0],
    };
    let order = (w.len() - 1) as f64;
    let span = (
        taus.iter().copied().fold(f64::INFINITY, f64::min),
        taus.iter().copied().fold(0.0, f64::max),
    );
    let ks = kernels(comps, dt, span);
    if ks.is_empty() || !(dt > 0.0) {
        return None;
    }
    let ms: Vec<f64> = taus.iter().map(|t| (t / dt).round().max(1.0)).collect();
    let counts: Vec<f64> = ms.iter().map(|m| samples as f64 - order * m).collect();
    if counts.iter().any(|c| !(*c >= 1.0)) {
        return None;
    }
    let n = taus.len();
    let mut s = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in i..n {
            let pair = Pair {
                w,
                m: ms[i],
                p: ms[j],
                mm: counts[i],
                mp: counts[j],
                ks: &ks,
                exact,
            };
            let v = pair.core() + pair.tails();
            s[i][j] = v;
            s[j][i] = v;
        }
    }
    if (0..n).any(|i| !(s[i][i] > 0.0 && s[i][i].is_finite())) {
        return None;
    }
    let r = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (s[i][j] / (s[i][i] * s[j][j]).sqrt()).clamp(-1.0, 1.0))
                .collect()
        })
        .collect();
    Some(r)
}

#[cfg(test)]
mod tests {
    use crate::analysis::estimators::Kind;
    use crate::analysis::identify::basis::Comp;
    use crate::analysis::identify::corr::{Pair, correlation, correlation_at, kernels};

    /// Direct covariance of Σ d_m² and Σ d_p² for white angle noise (d's are sums of the
    /// same independent samples): 2 Σ_t Σ_s c(t − s)², counted pair by pair.
    fn brute_white(m: usize, p: usize, n: usize) -> f64 {
        let w = [1.0, -2.0, 1.0];
        let (mm, mp) = (n - 2 * m, n - 2 * p);
        let mut s = 0.0;
        for t in 0..mm {
            for u in 0..mp {
                let mut c = 0.0;
                for (a, wa) in w.iter().enumerate() {
                    for (b, wb) in w.iter().enumerate() {
                        if t + a * m == u + b * p {
                            c += wa * wb;
                        }
                    }
                }
                s += c * c;
            }
        }
        s
    }

    #[test]
    fn white_angle_noise_matches_a_direct_count() {
        let n = 200;
        let taus = [1.0, 2.0, 4.0, 8.0];
        let r = correlation(Kind::Oadev, &[(Comp::Q, 1.0)], &taus, n, 1.0).unwrap();
        for (i, &mi) in [1usize, 2, 4, 8].iter().enumerate() {
            for (j, &mj) in [1usize, 2, 4, 8].iter().enumerate() {
                let want = brute_white(mi, mj, n)
                    / (brute_white(mi, mi, n) * brute_white(mj, mj, n)).sqrt();
                assert!(
                    (r[i][j] - want).abs() < 1e-12,
                    "{i} {j}: {} vs {want}",
                    r[i][j]
                );
            }
        }
    }

    #[test]
    fn long_strides_by_quadrature_agree_with_the_exact_sum() {
        // ARW, RRW and a Gauss–Markov term, every pair summed lag by lag and by quadrature.
        let comps = [(Comp::N, 1.0), (Comp::K, 1e-6), (Comp::Gm(300.0), 1e-3)];
        let taus = [50.0, 100.0, 200.0, 400.0];
        let args = (Kind::Oadev, &comps[..], &taus[..], 20_000, 1.0);
        let exact = correlation_at(args.0, args.1, args.2, args.3, args.4, 1e9).unwrap();
        let quad = correlation_at(args.0, args.1, args.2, args.3, args.4, 0.0).unwrap();
        for i in 0..4 {
            for j in 0..4 {
                assert!(
                    (exact[i][j] - quad[i][j]).abs() < 2e-3,
                    "{exact:?} {quad:?}"
                );
            }
        }
        assert!(exact[0][1] > 0.2 && exact[0][1] < 0.95, "{}", exact[0][1]);
    }

    #[test]
    fn the_tails_match_a_lag_by_lag_sum() {
        // A Gauss–Markov term only: its correlation reaches far beyond the overlap.
        let comps = [(Comp::Gm(40.0), 1.0)];
        let w = [1.0, -2.0, 1.0];
        let ks = kernels(&comps, 1.0, (1.0, 10.0));
        let pair = Pair {
            w: &w,
            m: 4.0,
            p: 8.0,
            mm: 3000.0 - 8.0,
            mp: 3000.0 - 16.0,
            ks: &ks,
            exact: 1e9,
        };
        let mut brute = 0.0;
        let mut l = -(pair.mp - 1.0);
        while l <= pair.mm - 1.0 {
            let inside = l >= -2.0 * pair.m && l <= 2.0 * pair.p;
            if !inside {
                brute += pair.count(l) * pair.c(l, false, false).powi(2);
            }
            l += 1.0;
        }
        let t = pair.tails();
        assert!((t - brute).abs() < 2e-3 * brute, "{t} vs {brute}");
    }
}
