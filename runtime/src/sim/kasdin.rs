//! Kasdin fractional-differencing flicker (1/f rate) generator, block form — the reference
//! generator for tests and benches (math-reference §1.3a).
//!
//! `H(z) = (1 − z⁻¹)^(−1/2)`: impulse response `h_0 = 1`, `h_k = h_{k−1}(k − 1/2)/k`; the
//! innovations have variance `B²` (IEEE 952 two-sided `B²/(2πf)` ⇔ one-sided `B²/(πf)`), so
//! the AVAR floor is `(2 ln2/π)B²` for large m (small-m table in [`crate::kernel::theory::kasdin_ratio`]).
//! Linear convolution by zero-padded real FFTs (length a power of two ≥ 2n), first n kept.
//! O(n) memory: use the GM sum for long records.

use std::vec::Vec;

use realfft::RealFftPlanner;

use crate::kernel::KernelError;
use crate::sim::stream::Stream;

/// `n` samples of flicker rate noise with coefficient `b`, drawing `n` normals from `stream`.
pub fn flicker(stream: &mut Stream, n: usize, b: f64) -> Result<Vec<f64>, KernelError> {
    if n == 0 {
        return Ok(Vec::new());
    }
    if n > (1 << 30) {
        return Err(KernelError::OutOfRange(
            "Kasdin block longer than 2^30 samples",
        ));
    }
    let len = (2 * n).next_power_of_two();
    let mut h = vec![0.0; len];
    h[0] = 1.0;
    for k in 1..n {
        h[k] = h[k - 1] * ((k as f64 - 0.5) / k as f64);
    }
    let mut w = vec![0.0; len];
    for x in &mut w[..n] {
        *x = b * stream.normal();
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(len);
    let inv = planner.plan_fft_inverse(len);
    let mut hs = fwd.make_output_vec();
    let mut ws = fwd.make_output_vec();
    let err = |_| KernelError::OutOfRange("FFT length mismatch");
    fwd.process(&mut h, &mut hs).map_err(err)?;
    fwd.process(&mut w, &mut ws).map_err(err)?;
    for (a, b) in ws.iter_mut().zip(&hs) {
        *a *= *b;
    }
    // The DC and Nyquist bins of a real signal's spectrum are real; rounding may leave a tiny
    // imaginary part that realfft rejects.
    ws[0].im = 0.0;
    if let Some(last) = ws.last_mut() {
        last.im = 0.0;
    }
    let mut out = inv.make_output_vec();
    inv.process(&mut ws, &mut out).map_err(err)?;
    let scale = 1.0 / len as f64;
    out.truncate(n);
    for x in &mut out {
        *x *= scale;
    }
    Ok(out)
}
