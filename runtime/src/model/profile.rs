//! Evaluation of the scene's profiles: the true rate ω(t) and the ambient temperature T_e(t).
//!
//! Bit-exact contract: piecewise-linear segments are `v0 + (v1 − v0)·((t − t0)/(t1 − t0))`
//! on the segment `t0 ≤ t < t1` (held at the ends); sinusoids are
//! `offset + Σ_i a_i·sin((2π·f_i)·t + φ_i)`, summed in component order, with `libm::sin`.
//! The cursor only speeds up monotone queries; any query order gives the same values.

use super::types::{AmbientProfile, RateProfile};

/// Piecewise-linear interpolation held at both ends; `cursor` caches the last segment (any
/// value is valid; it only speeds up monotone queries). Public so that generated simulators
/// evaluate their built-in profiles with the same arithmetic.
pub fn interp(ts: &[f64], vs: &[f64], t: f64, cursor: &mut usize) -> f64 {
    let n = ts.len().min(vs.len());
    if n == 0 {
        return f64::NAN;
    }
    if t <= ts[0] || n == 1 {
        return vs[0];
    }
    if t >= ts[n - 1] {
        return vs[n - 1];
    }
    let i = segment(ts, n, t, cursor);
    let (t0, t1, v0, v1) = (ts[i], ts[i + 1], vs[i], vs[i + 1]);
    v0 + (v1 - v0) * ((t - t0) / (t1 - t0))
}

/// Index i with `ts[i] ≤ t < ts[i+1]` (requires `ts[0] < t < ts[n-1]`... or `≤` at ts[0]).
fn segment(ts: &[f64], n: usize, t: f64, cursor: &mut usize) -> usize {
    let c = *cursor;
    if c + 1 < n && ts[c] <= t && t < ts[c + 1] {
        return c;
    }
    if c + 2 < n && ts[c + 1] <= t && t < ts[c + 2] {
        *cursor = c + 1;
        return c + 1;
    }
    // First index with ts[i] > t, minus one.
    let i = ts[..n]
        .partition_point(|&x| x <= t)
        .saturating_sub(1)
        .min(n.saturating_sub(2));
    *cursor = i;
    i
}

/// Piecewise-constant value: `values[i]` from `start_s[i]` until the next start, the first
/// value before `start_s[0]`, the last one after the last start (0.0 if empty). `cursor` as in
/// [`interp`]. Public so that generated simulators evaluate rate steps identically.
pub fn steps_at(start_s: &[f64], values: &[f64], t: f64, cursor: &mut usize) -> f64 {
    let n = start_s.len().min(values.len());
    if n == 0 {
        return 0.0;
    }
    if t < start_s[0] {
        return values[0];
    }
    if n == 1 || t >= start_s[n - 1] {
        return values[n - 1];
    }
    values[segment(start_s, n, t, cursor)]
}

/// The ambient temperature T_e(t), K.
#[derive(Debug, Clone)]
pub struct Ambient<'a> {
    p: &'a AmbientProfile,
    cursor: usize,
}

impl<'a> Ambient<'a> {
    /// Evaluator of `p`.
    pub fn new(p: &'a AmbientProfile) -> Self {
        Self { p, cursor: 0 }
    }
    /// T_e at time `t`, K (times should increase from call to call for speed; any order is correct).
    pub fn at(&mut self, t: f64) -> f64 {
        interp(&self.p.t_s, &self.p.temp_k, t, &mut self.cursor)
    }
}

/// The true angular rate ω(t), rad/s.
#[derive(Debug, Clone)]
pub struct Rate<'a> {
    p: &'a RateProfile,
    cursor: usize,
}

impl<'a> Rate<'a> {
    /// Evaluator of `p`.
    pub fn new(p: &'a RateProfile) -> Self {
        Self { p, cursor: 0 }
    }

    /// ω at time `t`, rad/s (times should increase from call to call for speed; any order is correct).
    pub fn at(&mut self, t: f64) -> f64 {
        match self.p {
            RateProfile::Static => 0.0,
            RateProfile::Constant(w) => *w,
            RateProfile::Steps {
                start_s,
                rates_rad_s,
            } => steps_at(start_s, rates_rad_s, t, &mut self.cursor),
            RateProfile::Sinusoid {
                offset_rad_s,
                components,
            } => {
                let mut acc = *offset_rad_s;
                for c in components {
                    acc += c.amplitude_rad_s
                        * libm::sin(core::f64::consts::TAU * c.frequency_hz * t + c.phase_rad);
                }
                acc
            }
            RateProfile::Table { t_s, rate_rad_s } => interp(t_s, rate_rad_s, t, &mut self.cursor),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_linear_and_held() {
        let p = AmbientProfile {
            t_s: vec![0.0, 10.0, 20.0],
            temp_k: vec![300.0, 310.0, 290.0],
        };
        let mut a = Ambient::new(&p);
        let mut b = Ambient::new(&p);
        let ts = [-1.0, 0.0, 5.0, 10.0, 15.0, 20.0, 99.0];
        let expect = [300.0, 300.0, 305.0, 310.0, 300.0, 290.0, 290.0];
        for (t, e) in ts.iter().zip(expect) {
            assert_eq!(a.at(*t), e);
        }
        // Out-of-order queries give the same values.
        for (t, e) in ts.iter().zip(expect).rev() {
            assert_eq!(b.at(*t), e);
        }
    }

    #[test]
    fn steps_hold_until_next_start() {
        let p = RateProfile::Steps {
            start_s: vec![0.0, 5.0, 7.0],
            rates_rad_s: vec![1.0, 2.0, 3.0],
        };
        let mut r = Rate::new(&p);
        let got: Vec<f64> = [0.0, 4.99, 5.0, 6.0, 7.0, 100.0]
            .iter()
            .map(|&t| r.at(t))
            .collect();
        assert_eq!(got, vec![1.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
    }
}
