//! The scene driver: runs a [`Simulator`] over a [`Scene`] (profiles, duration, rate).
//!
//! Sample `k` is at `t = k as f64 · dt`, `dt = 1/sample_rate`, `k = 0..round(duration·rate)`;
//! ω and T_e are the profiles evaluated at `t` ([`crate::model::profile`]). Output is identical
//! whatever the chunk sizes passed to [`SceneSim::fill`].

use std::vec::Vec;

use crate::model::profile::{Ambient, Rate};
use crate::model::{GyroModel, Scene, SceneTiming, validate_scene};
use crate::sim::simulator::{Driver, Output, SimError, Simulator, Terms};

/// One sample of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Sample time, s.
    pub t_s: f64,
    /// True rate ω, rad/s.
    pub rate_true_rad_s: f64,
    /// Ambient temperature T_e, K.
    pub temp_ambient_k: f64,
    /// Gyro temperature T, K.
    pub temp_gyro_k: f64,
    /// Output voltage, V.
    pub u_v: f64,
    /// The saturation clamp acted on this sample.
    pub saturated: bool,
}

/// A simulation of one scene and seed.
#[derive(Debug, Clone)]
pub struct SceneSim<'a> {
    sim: Simulator,
    rate: Rate<'a>,
    ambient: Ambient<'a>,
    dt: f64,
    k: u64,
    len: u64,
}

impl<'a> SceneSim<'a> {
    /// `seed` overrides the scene's seed; `duration_s` its duration.
    pub fn new(
        model: &GyroModel,
        scene: &'a Scene,
        seed: Option<u64>,
        duration_s: Option<f64>,
    ) -> Result<Self, SimError> {
        let SceneTiming { dt, len } = validate_scene(model, scene, duration_s)?;
        Ok(Self {
            sim: Simulator::new(model, seed.unwrap_or(scene.seed), dt)?,
            rate: Rate::new(&scene.rate),
            ambient: Ambient::new(&scene.ambient),
            dt,
            k: 0,
            len,
        })
    }

    /// Total number of samples of the run.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// True for a run of zero samples.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Samples not yet generated.
    pub fn remaining(&self) -> u64 {
        self.len - self.k
    }

    /// Sample period, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The underlying simulator.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    #[inline]
    fn inputs(&mut self) -> (f64, f64, f64) {
        let t = self.k as f64 * self.dt;
        self.k += 1;
        (t, self.rate.at(t), self.ambient.at(t))
    }

    fn sample(t: f64, w: f64, te: f64, o: Output) -> Sample {
        Sample {
            t_s: t,
            rate_true_rad_s: w,
            temp_ambient_k: te,
            temp_gyro_k: o.temp_gyro_k,
            u_v: o.u_v,
            saturated: o.saturated,
        }
    }

    /// Fill `buf` with the next samples; returns how many were written (0 at the end).
    pub fn fill(&mut self, buf: &mut [Sample]) -> usize {
        let n = buf.len().min(self.remaining() as usize);
        for s in &mut buf[..n] {
            let (t, w, te) = self.inputs();
            *s = Self::sample(t, w, te, self.sim.step(w, te));
        }
        n
    }

    /// [`SceneSim::fill`] with the random units generated on up to `threads` threads
    /// ([`Simulator::fill_parallel`]); bit-identical to `fill`.
    pub fn fill_parallel(&mut self, buf: &mut [Sample], threads: usize) -> usize {
        let n = buf.len().min(self.remaining() as usize);
        let mut t = Vec::with_capacity(n);
        let mut w = Vec::with_capacity(n);
        let mut te = Vec::with_capacity(n);
        for _ in 0..n {
            let (a, b, c) = self.inputs();
            t.push(a);
            w.push(b);
            te.push(c);
        }
        let mut out = vec![Output::default(); n];
        // Lengths are equal by construction, so this cannot fail.
        if self.sim.fill_parallel(&w, &te, &mut out, threads).is_err() {
            return 0;
        }
        for (i, s) in buf[..n].iter_mut().enumerate() {
            *s = Self::sample(t[i], w[i], te[i], out[i]);
        }
        n
    }

    /// Every remaining sample with the random units generated on up to `threads` threads,
    /// handed to `sink` a chunk at a time in order (bit-identical to `fill`). The whole run
    /// is one pipeline: `sink`'s work on a chunk overlaps the other threads' generation of
    /// the next. `sink`'s first error ends the run (the simulation is then spent).
    pub fn run_parallel<E>(
        &mut self,
        threads: usize,
        sink: impl FnMut(&[Sample]) -> Result<(), E>,
    ) -> Result<(), E> {
        let mut d = SceneDriver {
            rate: &mut self.rate,
            ambient: &mut self.ambient,
            dt: self.dt,
            k: &mut self.k,
            last: (0.0, 0.0, 0.0),
            buf: Vec::new(),
            sink,
            err: None,
        };
        let n = (self.len - *d.k) as usize;
        self.sim.fill_driven(n, threads, &mut d);
        d.err.map_or(Ok(()), Err)
    }

    /// Like [`SceneSim::fill`], with each term's contribution in `terms` (same length used:
    /// the shorter of the two buffers).
    pub fn fill_terms(&mut self, buf: &mut [Sample], terms: &mut [Terms]) -> usize {
        let n = buf.len().min(terms.len()).min(self.remaining() as usize);
        for (s, tm) in buf[..n].iter_mut().zip(&mut terms[..n]) {
            let (t, w, te) = self.inputs();
            let (o, x) = self.sim.step_terms(w, te);
            *s = Self::sample(t, w, te, o);
            *tm = x;
        }
        n
    }
}

/// [`SceneSim::run_parallel`]'s driver: the scene's profiles in, [`Sample`]s out to the sink
/// a chunk at a time.
struct SceneDriver<'s, 'a, F, E> {
    rate: &'s mut Rate<'a>,
    ambient: &'s mut Ambient<'a>,
    dt: f64,
    k: &'s mut u64,
    /// The inputs `(t, ω, T_e)` of the sample being simulated.
    last: (f64, f64, f64),
    buf: Vec<Sample>,
    sink: F,
    err: Option<E>,
}

impl<F: FnMut(&[Sample]) -> Result<(), E>, E> Driver for SceneDriver<'_, '_, F, E> {
    #[inline]
    fn inputs(&mut self) -> (f64, f64) {
        let t = *self.k as f64 * self.dt;
        *self.k += 1;
        self.last = (t, self.rate.at(t), self.ambient.at(t));
        (self.last.1, self.last.2)
    }
    #[inline]
    fn output(&mut self, o: Output) {
        let (t, w, te) = self.last;
        self.buf.push(SceneSim::sample(t, w, te, o));
    }
    fn chunk_done(&mut self) -> bool {
        let r = (self.sink)(&self.buf);
        self.buf.clear();
        r.map_err(|e| self.err = Some(e)).is_ok()
    }
}

impl Iterator for SceneSim<'_> {
    type Item = Sample;

    fn next(&mut self) -> Option<Sample> {
        if self.k >= self.len {
            return None;
        }
        let (t, w, te) = self.inputs();
        Some(Self::sample(t, w, te, self.sim.step(w, te)))
    }
}
