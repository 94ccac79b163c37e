//! All τ of OADEV/OHDEV in one cache-blocked pass (issue 16 item 2).
//!
//! One τ at a time, every τ streams θ from memory again: on 1e7 samples that is 23 passes over
//! 80 MB, memory-bound. Here the terms k are walked in blocks of [`BLOCK`] and every m is
//! summed over the block before moving on, so the block's θ (and, for m below the block size,
//! the lagged values too) is read from memory once for all τ; only the lagged streams of the
//! few long τ come from memory.
//!
//! The sums keep the bits of the one-τ computation ([`super::estimators`]): per m the same
//! chunks of `CHUNK` terms, term k into accumulator k mod 4 in k order, chunk totals added in
//! chunk order. Blocks only change when a term is added, not in what order, so each result is
//! identical whatever the block size or thread count (tested against the per-τ code).

use std::vec::Vec;

use super::angle::{CHUNK, Ph};

/// Terms per block: 2 × 64 KiB of θ (the block and its lag) stays in L2.
const BLOCK: usize = 1 << 13;
const _: () = assert!(CHUNK.is_multiple_of(BLOCK) && BLOCK.is_multiple_of(4));

/// `acc[k mod 4] += d_k²` for k in lo..hi (global k; lo a multiple of 4), d the lag-m
/// difference of order `D` (2 or 3). Four-wide chunks without bounds checks, so the compiler
/// keeps the four accumulators in vector registers.
#[inline(always)]
fn block_ssq<T: Ph, const D: usize>(x: &[T], m: usize, lo: usize, hi: usize, acc: &mut [f64; 4]) {
    let len = hi - lo;
    let n4 = len / 4 * 4;
    let a = &x[lo..hi];
    let b = &x[lo + m..hi + m];
    let c = &x[lo + 2 * m..hi + 2 * m];
    let quads = a[..n4]
        .chunks_exact(4)
        .zip(b[..n4].chunks_exact(4))
        .zip(c[..n4].chunks_exact(4));
    if D == 2 {
        for ((a4, b4), c4) in quads {
            for (j, s) in acc.iter_mut().enumerate() {
                let d = T::d2(a4[j], b4[j], c4[j]);
                *s += d * d;
            }
        }
        for k in n4..len {
            let d = T::d2(a[k], b[k], c[k]);
            acc[k % 4] += d * d;
        }
    } else {
        let e = &x[lo + 3 * m..hi + 3 * m];
        for (((a4, b4), c4), e4) in quads.zip(e[..n4].chunks_exact(4)) {
            for (j, s) in acc.iter_mut().enumerate() {
                let d = T::d3(a4[j], b4[j], c4[j], e4[j]);
                *s += d * d;
            }
        }
        for k in n4..len {
            let d = T::d3(a[k], b[k], c[k], e[k]);
            acc[k % 4] += d * d;
        }
    }
}

/// The chunk totals of every m over chunks `c0..c1` (`parts[i][c - c0]`).
fn chunk_range<T: Ph, const D: usize>(
    x: &[T],
    ms: &[usize],
    c0: usize,
    c1: usize,
) -> Vec<Vec<f64>> {
    let nx = x.len();
    let mut parts = vec![Vec::with_capacity(c1 - c0); ms.len()];
    for c in c0..c1 {
        let lo = c * CHUNK;
        let mut acc = vec![[0.0f64; 4]; ms.len()];
        let mut b = lo;
        while b < lo + CHUNK {
            let mut any = false;
            for (i, &m) in ms.iter().enumerate() {
                let n = nx - D * m;
                let hi = (b + BLOCK).min(lo + CHUNK).min(n);
                if b < hi {
                    block_ssq::<T, D>(x, m, b, hi, &mut acc[i]);
                    any = true;
                }
            }
            if !any {
                break;
            }
            b += BLOCK;
        }
        for (i, &m) in ms.iter().enumerate() {
            if lo < nx - D * m {
                let a = acc[i];
                parts[i].push((a[0] + a[1]) + (a[2] + a[3]));
            }
        }
    }
    parts
}

/// Σ_k d_k² for every m in `ms` (each with nx − D·m ≥ 1 terms), D = 2 (OADEV) or 3 (OHDEV).
pub(crate) fn multi_ssq<T: Ph>(x: &[T], d: usize, ms: &[usize], threads: usize) -> Vec<f64> {
    let nx = x.len();
    let Some(&m_min) = ms.iter().min() else {
        return Vec::new();
    };
    let chunks = (nx - d * m_min).div_ceil(CHUNK);
    let threads = threads.clamp(1, chunks.max(1));
    let run = |c0: usize, c1: usize| {
        if d == 2 {
            chunk_range::<T, 2>(x, ms, c0, c1)
        } else {
            chunk_range::<T, 3>(x, ms, c0, c1)
        }
    };
    let pieces: Vec<Vec<Vec<f64>>> = if threads <= 1 {
        vec![run(0, chunks)]
    } else {
        // Contiguous chunk ranges, one per thread; the totals are added in chunk order.
        let per = chunks.div_ceil(threads);
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads)
                .map(|t| {
                    let (c0, c1) = ((t * per).min(chunks), ((t + 1) * per).min(chunks));
                    s.spawn(move || run(c0, c1))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect()
        })
    };
    (0..ms.len())
        .map(|i| pieces.iter().flat_map(|p| p[i].iter()).sum())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::estimators::{chunked_sum, ssq_d2, ssq_d3};

    /// The one-pass sums have the bits of the one-τ-at-a-time sums (the oracle kept in
    /// estimators.rs), for f64 and i64, both difference orders, any thread count, on a record
    /// longer than a chunk with τ below, at and above the block size.
    #[test]
    fn equals_the_per_tau_sums_bit_for_bit() {
        let n = 2 * CHUNK + 12_345;
        let mut s = 1u64;
        let y: Vec<f64> = (0..n)
            .scan(0.0, |acc, _| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                *acc += (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                Some(*acc)
            })
            .collect();
        let codes: Vec<i64> = y.iter().map(|v| (v * 1e3).round() as i64).collect();
        let ms = [1, 2, 3, 7, 64, 4095, 8192, 8193, 50_000, 150_000];
        for threads in [1, 2, 3] {
            for d in [2, 3] {
                let got = multi_ssq(&y, d, &ms, threads);
                let goti = multi_ssq(&codes, d, &ms, threads);
                for (i, &m) in ms.iter().enumerate() {
                    let terms = n - d * m;
                    let (want, wanti) = if d == 2 {
                        (
                            chunked_sum(terms, threads, |lo, hi| ssq_d2(&y, m, lo, hi)),
                            chunked_sum(terms, threads, |lo, hi| ssq_d2(&codes, m, lo, hi)),
                        )
                    } else {
                        (
                            chunked_sum(terms, threads, |lo, hi| ssq_d3(&y, m, lo, hi)),
                            chunked_sum(terms, threads, |lo, hi| ssq_d3(&codes, m, lo, hi)),
                        )
                    };
                    assert_eq!(got[i].to_bits(), want.to_bits(), "f64 d={d} m={m}");
                    assert_eq!(goti[i].to_bits(), wanti.to_bits(), "i64 d={d} m={m}");
                }
            }
        }
    }
}
