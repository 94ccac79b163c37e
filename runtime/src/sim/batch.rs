//! The batch path of the generic model: the random units of a chunk of samples generated
//! unit by unit into struct-of-arrays buffers (one monomorphic loop per kind, no `dyn`), on
//! up to `threads` threads, then the Gauss–Markov sums folded lane-wise in the fixed order.
//!
//! Bit-exactness: each unit draws only from its own stream, so the order in which units are
//! generated (and the thread that does it) cannot change its values; the sums are the same
//! left folds as [`GmSum::step`] (`((x_0 + x_1) + x_2) + …`, first term assigned, not added to
//! 0.0), done per sample index. So every chunk size and thread count gives the bits of the
//! per-sample [`crate::sim::simulator::Simulator::fill`].
//!
//! Multi-rate sections (`every > 1`) cost one draw per update and are never buffered: the fold
//! adds their held value over each run of samples, advancing the section at run starts.
//!
//! Two threads and more: a pipeline of two chunk buffers. While the calling thread folds and
//! consumes chunk c (the serial per-sample part of the model) and then generates its share of
//! chunk c+1, the other threads generate the rest of chunk c+1. The shares start balanced
//! with the serial part counted as [`SERIAL_COST`] draws per sample and are re-split after
//! every chunk from the measured times (the caller's part varies: the model alone, or the
//! model and writing the samples), which cannot change a value: a unit's numbers depend on
//! its stream only, not on the thread that draws them.

use std::vec::Vec;

use crate::sim::noise::{Arw, GmSum, GmTerm, Quantization, Rrw};

/// The per-sample random terms of one chunk, in the simulator's fold order; `None`: absent.
#[derive(Debug, Default)]
pub(crate) struct ChunkNoise {
    pub(crate) q: Option<Vec<f64>>,
    pub(crate) arw: Option<Vec<f64>>,
    pub(crate) rrw: Option<Vec<f64>>,
    /// Bias-instability sum per sample.
    pub(crate) bi: Option<Vec<f64>>,
    /// Gauss–Markov sum per sample.
    pub(crate) gm: Option<Vec<f64>>,
    /// Buffers of the exact GM sections (BI first, then GM), reused between chunks.
    lanes: Vec<Vec<f64>>,
}

/// The serial part's first estimated cost (fold, then the caller's per-sample model), in
/// normal draws per sample, for balancing the calling thread's share of the generation.
const SERIAL_COST: usize = 2;

fn resize(slot: &mut Option<Vec<f64>>, present: bool, n: usize) {
    match (present, slot.as_mut()) {
        (true, Some(v)) => v.resize(n, 0.0),
        (true, None) => *slot = Some(vec![0.0; n]),
        (false, _) => *slot = None,
    }
}

/// The random units of one simulator, borrowed for a run of chunks.
pub(crate) struct Units<'a> {
    pub(crate) q: Option<&'a mut Quantization>,
    pub(crate) n: Option<&'a mut Arw>,
    pub(crate) rrw: Option<&'a mut Rrw>,
    pub(crate) bi: Option<&'a mut GmSum>,
    pub(crate) gm: Option<&'a mut GmSum>,
}

/// A unit that fills a buffer per chunk, and the buffer it owns in [`ChunkNoise`].
enum Gen<'a> {
    Q(&'a mut Quantization),
    Arw(&'a mut Arw),
    Rrw(&'a mut Rrw),
    /// An exact GM section and its lane.
    Gm(&'a mut GmTerm, usize),
}

impl Gen<'_> {
    /// Normal draws per sample: the relative cost, for balancing threads.
    fn cost(&self) -> usize {
        match self {
            Gen::Rrw(..) => 2,
            _ => 1,
        }
    }
}

/// The buffer slots a chunk's generators write, split out of one [`ChunkNoise`].
struct Slots<'b> {
    q: Option<&'b mut [f64]>,
    arw: Option<&'b mut [f64]>,
    rrw: Option<&'b mut [f64]>,
    lanes: Vec<Option<&'b mut [f64]>>,
}

fn take(v: &mut Option<Vec<f64>>, n: usize) -> Option<&mut [f64]> {
    v.as_mut().map(|v| &mut v[..n])
}

impl ChunkNoise {
    fn resize(&mut self, u: &Layout, n: usize) {
        resize(&mut self.q, u.q, n);
        resize(&mut self.arw, u.arw, n);
        resize(&mut self.rrw, u.rrw, n);
        resize(&mut self.bi, u.bi, n);
        resize(&mut self.gm, u.gm, n);
        self.lanes.resize_with(u.lanes, Vec::new);
        for l in &mut self.lanes {
            l.resize(n, 0.0);
        }
    }

    fn slots(&mut self, n: usize) -> Slots<'_> {
        Slots {
            q: take(&mut self.q, n),
            arw: take(&mut self.arw, n),
            rrw: take(&mut self.rrw, n),
            lanes: self.lanes.iter_mut().map(|l| Some(&mut l[..n])).collect(),
        }
    }
}

/// Which buffers a run needs.
struct Layout {
    q: bool,
    arw: bool,
    rrw: bool,
    bi: bool,
    gm: bool,
    lanes: usize,
}

/// Run `gens` (one thread's share) for one chunk into `slots`.
fn run_share(gens: &mut [&mut Gen<'_>], slots: &mut [Option<&mut [f64]>]) {
    for (g, slot) in gens.iter_mut().zip(slots.iter_mut()) {
        let Some(b) = slot.take() else { continue };
        match g {
            Gen::Q(u) => b.iter_mut().for_each(|x| *x = u.step()),
            Gen::Arw(u) => b.iter_mut().for_each(|x| *x = u.step()),
            Gen::Rrw(u) => b.iter_mut().for_each(|x| *x = u.step()),
            // Exact sections only (every = 1): the plain AR(1) step, no countdown.
            Gen::Gm(u, _) => {
                let (phi, drive) = (u.section.phi, u.section.drive);
                let mut x = u.section.x;
                for o in b.iter_mut() {
                    x = phi * x + drive * u.stream.normal();
                    *o = x;
                }
                u.section.x = x;
            }
        }
    }
}

/// Generate `len` samples of every unit chunk by chunk (`chunk` samples at most) and hand
/// each chunk to `consume(noise, start, n)` in order, on the calling thread; `consume`
/// returning false ends the run (the units are then ahead of what was consumed).
pub(crate) fn run(
    u: Units<'_>,
    len: usize,
    chunk: usize,
    threads: usize,
    mut consume: impl FnMut(&ChunkNoise, usize, usize) -> bool,
) {
    let layout = Layout {
        q: u.q.is_some(),
        arw: u.n.is_some(),
        rrw: u.rrw.is_some(),
        bi: u.bi.is_some(),
        gm: u.gm.is_some(),
        lanes: [&u.bi, &u.gm]
            .iter()
            .map(|s| {
                s.as_ref()
                    .map_or(0, |s| s.terms.iter().filter(|t| t.every == 1).count())
            })
            .sum(),
    };
    let Units { q, n, rrw, bi, gm } = u;
    let mut gens: Vec<Gen> = Vec::new();
    gens.extend(q.map(Gen::Q));
    gens.extend(n.map(Gen::Arw));
    gens.extend(rrw.map(Gen::Rrw));
    // Exact sections get lanes in unit order; held ones stay for the fold, where `order`
    // says for each sum which lane (or the next held section) comes next.
    let mut held: [Vec<&mut GmTerm>; 2] = [Vec::new(), Vec::new()];
    let mut order: [Vec<Option<usize>>; 2] = [Vec::new(), Vec::new()];
    let mut lane = 0;
    for (g, sum) in [bi, gm].into_iter().enumerate() {
        for t in sum.into_iter().flat_map(|s| s.terms.iter_mut()) {
            if t.every == 1 {
                gens.push(Gen::Gm(t, lane));
                order[g].push(Some(lane));
                lane += 1;
            } else {
                held[g].push(t);
                order[g].push(None);
            }
        }
    }
    let threads = threads.clamp(1, gens.len().max(1));
    let mut serial = SERIAL_COST as f64;
    let mut shares = split(gens.iter_mut().collect(), threads, serial);

    let mut bufs = [ChunkNoise::default(), ChunkNoise::default()];
    let size = |start: usize| chunk.min(len - start);
    let mut start = 0;
    if len == 0 {
        return;
    }
    bufs[0].resize(&layout, size(0));
    pipeline(&mut shares, &mut bufs[0], size(0), || {});
    let mut cur = 0;
    let mut go = true;
    while go && start < len {
        let n = size(start);
        let next_start = start + n;
        let (a, b) = bufs.split_at_mut(1);
        let (now, next) = if cur == 0 {
            (&mut a[0], &mut b[0])
        } else {
            (&mut b[0], &mut a[0])
        };
        let mut fold_and_consume = |now: &mut ChunkNoise, held: &mut [Vec<&mut GmTerm>; 2]| {
            if let Some(sum) = now.bi.as_mut() {
                fold(sum, &order[0], &now.lanes, &mut held[0]);
            }
            if let Some(sum) = now.gm.as_mut() {
                fold(sum, &order[1], &now.lanes, &mut held[1]);
            }
            go = consume(now, start, n);
        };
        if next_start < len {
            let m = size(next_start);
            next.resize(&layout, m);
            let t = pipeline(&mut shares, next, m, || fold_and_consume(now, &mut held));
            if threads > 1 {
                serial = rebalance(&mut shares, serial, &t);
            }
        } else {
            fold_and_consume(now, &mut held);
        }
        start = next_start;
        cur = 1 - cur;
    }
}

/// Slots of `buf` per share, in each share's generator order.
fn split_slots<'b>(
    shares: &[Vec<&mut Gen<'_>>],
    buf: &'b mut ChunkNoise,
    n: usize,
) -> Vec<Vec<Option<&'b mut [f64]>>> {
    let mut s = buf.slots(n);
    shares
        .iter()
        .map(|share| {
            share
                .iter()
                .map(|g| match g {
                    Gen::Q(_) => s.q.take(),
                    Gen::Arw(_) => s.arw.take(),
                    Gen::Rrw(_) => s.rrw.take(),
                    Gen::Gm(_, l) => s.lanes[*l].take(),
                })
                .collect()
        })
        .collect()
}

/// The generators in `threads` shares: heaviest first to the least loaded, share 0 (the
/// calling thread) starting with the serial part's `serial` cost units when there is a
/// pipeline. Which thread runs a unit never changes its values, so any split gives the
/// same bits.
fn split<'g, 'u>(
    mut gens: Vec<&'g mut Gen<'u>>,
    threads: usize,
    serial: f64,
) -> Vec<Vec<&'g mut Gen<'u>>> {
    let mut loads = vec![0.0; threads];
    if threads > 1 {
        loads[0] = serial;
    }
    let mut shares: Vec<Vec<&mut Gen>> = (0..threads).map(|_| Vec::new()).collect();
    gens.sort_by_key(|g| std::cmp::Reverse(g.cost()));
    for g in gens {
        let i = (0..threads).fold(0, |m, i| if loads[i] < loads[m] { i } else { m });
        loads[i] += g.cost() as f64;
        shares[i].push(g);
    }
    shares
}

/// Seconds one pipeline step took: the calling thread's serial part, and each share.
struct Timing {
    first: f64,
    shares: Vec<f64>,
}

/// The serial part's cost re-estimated from `t` (in the units' cost per second, smoothed
/// over chunks) and the shares re-split with it, so the caller's work on a chunk (the
/// model, writing the samples) and the other threads' generation of the next take the
/// same time.
fn rebalance(shares: &mut Vec<Vec<&mut Gen<'_>>>, serial: f64, t: &Timing) -> f64 {
    let cost: usize = shares.iter().flatten().map(|g| g.cost()).sum();
    let secs: f64 = t.shares.iter().sum();
    if cost == 0 || secs <= 0.0 {
        return serial;
    }
    let serial = 0.5 * serial + 0.5 * t.first * cost as f64 / secs;
    let threads = shares.len();
    let gens: Vec<&mut Gen> = shares.drain(..).flatten().collect();
    *shares = split(gens, threads, serial);
    serial
}

/// Shares 1.. generate into `buf` on their threads while this thread runs `first`, then
/// share 0's part.
fn pipeline(
    shares: &mut [Vec<&mut Gen<'_>>],
    buf: &mut ChunkNoise,
    n: usize,
    first: impl FnOnce(),
) -> Timing {
    let timed = |f: &mut dyn FnMut()| {
        let t0 = std::time::Instant::now();
        f();
        t0.elapsed().as_secs_f64()
    };
    let mut slots = split_slots(shares, buf, n).into_iter();
    let mut shares = shares.iter_mut();
    let mut first = Some(first);
    let mut first = || first.take().map_or((), |f| f());
    let (Some(mine), Some(mut my_slots)) = (shares.next(), slots.next()) else {
        first();
        return Timing {
            first: 0.0,
            shares: Vec::new(),
        };
    };
    std::thread::scope(|s| {
        let hs: Vec<_> = shares
            .zip(slots)
            .map(|(share, mut sl)| s.spawn(move || timed(&mut || run_share(share, &mut sl))))
            .collect();
        let first = timed(&mut first);
        let mut times = vec![timed(&mut || run_share(mine, &mut my_slots))];
        times.extend(
            hs.into_iter()
                .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))),
        );
        Timing {
            first,
            shares: times,
        }
    })
}

/// `sum[i] = ((x_0[i] + x_1[i]) + …)` over the sections in unit order: `order[j]` is the lane
/// of exact section j, `None` for the next held section (advanced here, one run at a time).
fn fold(sum: &mut [f64], order: &[Option<usize>], lanes: &[Vec<f64>], held: &mut [&mut GmTerm]) {
    let mut held = held.iter_mut();
    for (j, o) in order.iter().enumerate() {
        match *o {
            Some(l) => {
                let lane = &lanes[l][..sum.len()];
                if j == 0 {
                    sum.copy_from_slice(lane);
                } else {
                    sum.iter_mut().zip(lane).for_each(|(s, x)| *s += x);
                }
            }
            None => {
                let t = held.next().expect("one held term per None");
                let mut i = 0;
                while i < sum.len() {
                    // This sample's value, then the `left` samples that hold it.
                    let x = t.step();
                    let run = (t.left as usize + 1).min(sum.len() - i);
                    t.left -= (run - 1) as u32;
                    let seg = &mut sum[i..i + run];
                    if j == 0 {
                        seg.fill(x);
                    } else {
                        seg.iter_mut().for_each(|s| *s += x);
                    }
                    i += run;
                }
            }
        }
    }
}
