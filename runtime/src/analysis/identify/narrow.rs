//! A narrow-band rate component: a stationary Gaussian rate whose autocovariance is a damped
//! cosine, r(h) = σ² e^(−|h|/Tc) cos(2π f0 h) (a lightly damped second-order resonance, or a
//! vibration line of width 1/(π Tc) aliased into the band). Its Allan variance is the
//! first-order Gauss–Markov formula continued to the complex pole λ = 1/Tc − i2πf0: both are
//! linear in r, and r(h) = σ² Re e^(−λ|h|).
//!
//! Sampled at dt, the cluster sums see r at integer lags only, r(k) = σ² Re z^|k| with
//! z = e^(−λ dt); the AR(1) closed form (exact at every integer m, [`gm_discrete_at`]) holds
//! for complex z as it is a polynomial identity in z:
//! A(m) = Re[m + 2z(m(1−z) − (1−z^m))/(1−z)² − z(1−z^m)²/(1−z)²] / m².
//!
//! [`gm_discrete_at`]: crate::kernel::theory::gm_discrete_at

/// A complex number (only what the two formulas need).
#[derive(Debug, Clone, Copy, PartialEq)]
struct C(f64, f64);

impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn scale(self, k: f64) -> C {
        C(self.0 * k, self.1 * k)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    /// e^(−x·(a − ib)) for the pole (a, b) = (1/Tc, 2πf0): the exponent's real part is −x·a.
    fn exp_neg(x: f64, a: f64, b: f64) -> C {
        let r = (-x * a).exp();
        C(r * (x * b).cos(), r * (x * b).sin())
    }
    /// −expm1(−x·(a − ib)) = 1 − e^(−x·λ), accurate for small |xλ|.
    fn one_minus_exp_neg(x: f64, a: f64, b: f64) -> C {
        // 1 − e^(−u)(cos v + i sin v) = −expm1(−u) + e^(−u)(1 − cos v) − i e^(−u) sin v.
        let (u, v) = (x * a, x * b);
        let e = (-u).exp();
        let half = (0.5 * v).sin();
        C(-libm::expm1(-u) + e * 2.0 * half * half, -e * v.sin())
    }
}

/// Unit-σ² Allan variance of the narrow-band rate at τ = m·dt (m real ≥ 1; exact at every
/// integer m).
pub fn avar_discrete(f0: f64, tc: f64, dt: f64, m: f64) -> f64 {
    let (a, b) = (1.0 / tc, 2.0 * core::f64::consts::PI * f0);
    let z = C::exp_neg(dt, a, b);
    let one_z = C::one_minus_exp_neg(dt, a, b);
    let one_zm = C::one_minus_exp_neg(m * dt, a, b);
    let d2 = one_z.mul(one_z);
    let s = one_z.scale(m).sub(one_zm).mul(z).scale(2.0).div(d2);
    let c = one_zm.mul(one_zm).mul(z).div(d2);
    let inner = C(m, 0.0).add(s).sub(c);
    (inner.0 / (m * m)).max(0.0)
}

/// Unit-σ² Allan variance of the continuous-time narrow-band rate at τ:
/// Re[(2x − 3 + 4e^−x − e^−2x)/x²], x = λτ.
pub fn avar_continuous(f0: f64, tc: f64, tau: f64) -> f64 {
    let (a, b) = (1.0 / tc, 2.0 * core::f64::consts::PI * f0);
    let x = C(tau * a, -tau * b);
    let mag = (x.0 * x.0 + x.1 * x.1).sqrt();
    let v = if mag < 1e-3 {
        // (2/3)x − x²/2 + (7/30)x³: the constants and linear terms cancel exactly.
        let x2 = x.mul(x);
        x.scale(2.0 / 3.0)
            .sub(x2.scale(0.5))
            .add(x2.mul(x).scale(7.0 / 30.0))
    } else {
        // 2x − 4(1 − e^−x) + (1 − e^−2x), over x².
        let e1 = C::one_minus_exp_neg(tau, a, b);
        let e2 = C::one_minus_exp_neg(2.0 * tau, a, b);
        x.scale(2.0).sub(e1.scale(4.0)).add(e2).div(x.mul(x))
    };
    v.0.max(0.0)
}

#[cfg(test)]
mod tests {
    use crate::analysis::identify::narrow::{avar_continuous, avar_discrete};

    /// AVAR(m) = (1/m²) Σ_{|d|<m} (m − |d|)(r(d) − r(m + d)), lag by lag.
    fn lag_sum(f0: f64, tc: f64, dt: f64, m: usize) -> f64 {
        let r = |k: i64| {
            let h = (k.unsigned_abs() as f64) * dt;
            (-h / tc).exp() * (2.0 * core::f64::consts::PI * f0 * h).cos()
        };
        let mi = m as i64;
        let mut s = 0.0;
        for d in -(mi - 1)..mi {
            s += (mi - d.abs()) as f64 * (r(d) - r(mi + d));
        }
        s / (m * m) as f64
    }

    #[test]
    fn closed_form_matches_the_lag_by_lag_sum() {
        for (f0, tc) in [
            (25.0, 0.5),
            (25.0, 0.02),
            (3.0, 2.0),
            (41.0, 0.1),
            (0.2, 30.0),
        ] {
            for m in [1usize, 2, 3, 4, 7, 16, 100, 1000] {
                let (c, l) = (
                    avar_discrete(f0, tc, 0.01, m as f64),
                    lag_sum(f0, tc, 0.01, m),
                );
                assert!(
                    (c - l).abs() <= 1e-9 * l.abs().max(1e-6),
                    "{f0} {tc} m {m}: {c} vs {l}"
                );
            }
        }
    }

    #[test]
    fn zero_frequency_is_the_gauss_markov_formula() {
        for m in [1.0, 3.0, 50.0] {
            let g = crate::kernel::theory::gm_discrete_at(1.0, 0.01 / 0.3, m);
            let n = avar_discrete(0.0, 0.3, 0.01, m);
            assert!((g - n).abs() < 1e-12 * g, "{g} vs {n}");
        }
        for tau in [1e-4, 0.01, 1.0, 100.0] {
            let g = crate::kernel::theory::gm_continuous(1.0, tau, 0.3);
            let n = avar_continuous(0.0, 0.3, tau);
            assert!((g - n).abs() < 1e-9 * g, "{tau}: {g} vs {n}");
        }
    }

    #[test]
    fn fine_sampling_approaches_the_continuous_form() {
        for tau in [0.05, 0.2, 1.0, 10.0] {
            let (dt, f0, tc) = (1e-5, 2.0, 0.5);
            let d = avar_discrete(f0, tc, dt, tau / dt);
            let c = avar_continuous(f0, tc, tau);
            assert!((d - c).abs() < 1e-3 * c, "{tau}: {d} vs {c}");
        }
    }

    /// Overlapping AVAR of a record at cluster size m (cumulative sums).
    fn oavar(y: &[f64], m: usize) -> f64 {
        let mut cs = vec![0.0; y.len() + 1];
        for (i, v) in y.iter().enumerate() {
            cs[i + 1] = cs[i] + v;
        }
        let n = y.len() - 2 * m + 1;
        let mut s = 0.0;
        for t in 0..n {
            let d = (cs[t + 2 * m] - 2.0 * cs[t + m] + cs[t]) / m as f64;
            s += d * d;
        }
        s / (2.0 * n as f64)
    }

    #[test]
    fn simulated_records_match_the_formula() {
        // Re of a complex AR(1) with pole z has autocovariance Re z^|k| at unit variance.
        let (f0, tc, dt) = (24.0f64, 0.3f64, 0.01f64);
        let (rho, w) = ((-dt / tc).exp(), 2.0 * core::f64::consts::PI * f0 * dt);
        let (zr, zi) = (rho * w.cos(), rho * w.sin());
        let g = (1.0 - rho * rho).sqrt();
        // SplitMix64 and Box–Muller: the test needs nothing else (rand is the simulator's).
        let mut state = 17u64;
        let mut uniform = || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut x = state;
            x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((x ^ (x >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut normal = || {
            let (u, v) = (uniform().max(1e-300), uniform());
            (-2.0 * u.ln()).sqrt() * (2.0 * core::f64::consts::PI * v).cos()
        };
        let ms = [1usize, 2, 4, 8, 32];
        let records = 40;
        let mut est = vec![Vec::new(); ms.len()];
        for _ in 0..records {
            let (mut a, mut b) = (normal(), normal());
            let y: Vec<f64> = (0..20_000)
                .map(|_| {
                    let (e1, e2) = (normal(), normal());
                    (a, b) = (zr * a - zi * b + g * e1, zi * a + zr * b + g * e2);
                    a
                })
                .collect();
            for (k, &m) in ms.iter().enumerate() {
                est[k].push(oavar(&y, m));
            }
        }
        for (k, &m) in ms.iter().enumerate() {
            let n = records as f64;
            let mean = est[k].iter().sum::<f64>() / n;
            let sd = (est[k].iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let want = avar_discrete(f0, tc, dt, m as f64);
            // 99.9 % two-sided interval of the mean over the records.
            assert!(
                (mean - want).abs() < 3.3 * sd / n.sqrt(),
                "m {m}: {mean} ± {} vs {want}",
                sd / n.sqrt()
            );
        }
    }
}
