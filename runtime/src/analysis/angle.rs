//! The stored angle sample types the estimators sum over, and the fixed chunking of their
//! parallel sums (shared by the per-τ estimators and the all-τ pass in `multi`).

/// Stored angle sample: the differences are formed in the storage type (exact for i64,
/// whose |θ| is bounded at build time) and converted to f64 afterwards.
pub(crate) trait Ph: Copy + Send + Sync {
    fn d2(a: Self, b: Self, c: Self) -> f64;
    fn d3(a: Self, b: Self, c: Self, d: Self) -> f64;
    /// 2p − v (TOTDEV reflection).
    fn reflect(p: Self, v: Self) -> Self;
    /// Window sums of second differences for MDEV: exact i128 for integers, f64
    /// (periodically re-summed) otherwise.
    type W: Copy
        + Send
        + Sync
        + Default
        + core::ops::Add<Output = Self::W>
        + core::ops::Sub<Output = Self::W>;
    fn d2w(a: Self, b: Self, c: Self) -> Self::W;
    /// The zero of `W` (0.0 or 0).
    #[inline(always)]
    fn wzero() -> Self::W {
        Self::W::default()
    }
    #[inline(always)]
    fn wadd(a: Self::W, b: Self::W) -> Self::W {
        a + b
    }
    #[inline(always)]
    fn wsub(a: Self::W, b: Self::W) -> Self::W {
        a - b
    }
    fn wf(w: Self::W) -> f64;
    const EXACT: bool;
}

impl Ph for f64 {
    #[inline(always)]
    fn d2(a: f64, b: f64, c: f64) -> f64 {
        (c - b) - (b - a)
    }
    #[inline(always)]
    fn d3(a: f64, b: f64, c: f64, d: f64) -> f64 {
        (d - a) - 3.0 * (c - b)
    }
    #[inline(always)]
    fn reflect(p: f64, v: f64) -> f64 {
        p + (p - v)
    }
    type W = f64;
    #[inline(always)]
    fn d2w(a: f64, b: f64, c: f64) -> f64 {
        (c - b) - (b - a)
    }
    #[inline(always)]
    fn wf(w: f64) -> f64 {
        w
    }
    const EXACT: bool = false;
}

impl Ph for i64 {
    #[inline(always)]
    fn d2(a: i64, b: i64, c: i64) -> f64 {
        (c - 2 * b + a) as f64
    }
    #[inline(always)]
    fn d3(a: i64, b: i64, c: i64, d: i64) -> f64 {
        (d - 3 * c + 3 * b - a) as f64
    }
    #[inline(always)]
    fn reflect(p: i64, v: i64) -> i64 {
        2 * p - v
    }
    type W = i128;
    #[inline(always)]
    fn d2w(a: i64, b: i64, c: i64) -> i128 {
        i128::from(c - 2 * b + a)
    }
    #[inline(always)]
    fn wf(w: i128) -> f64 {
        w as f64
    }
    const EXACT: bool = true;
}

/// Terms per chunk of the parallel sums (fixed: the summation order must not depend on
/// the thread count).
pub(crate) const CHUNK: usize = 1 << 18;
