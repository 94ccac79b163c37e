//! The IMU scene driver: an [`ImuSimulator`] over an [`ImuScene`], sample by sample.

use crate::imu::ImuModel;
use crate::imu::scene::{ImuScene, Inputs};
use crate::imu::sim::{ImuOutput, ImuSimulator};
use crate::model::profile::{Ambient, Rate};
use crate::model::{SceneTiming, SimError, validate_scene};

/// One sample of an IMU scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSample {
    /// Sample time, s.
    pub t_s: f64,
    /// Segment index.
    pub segment: usize,
    /// The true inputs.
    pub inputs: Inputs,
    /// Ambient temperature, K.
    pub temp_ambient_k: f64,
    /// The six channels' outputs.
    pub output: ImuOutput,
}

/// A simulation of one IMU scene: sample `k` at `t = k·dt`, as the single-axis driver.
#[derive(Debug, Clone)]
pub struct ImuSceneSim<'a> {
    sim: ImuSimulator,
    scene: &'a ImuScene,
    rate: Rate<'a>,
    ambient: Ambient<'a>,
    dt: f64,
    k: u64,
    len: u64,
    seg: usize,
}

impl<'a> ImuSceneSim<'a> {
    /// `seed` overrides the scene's seed.
    pub fn new(model: &ImuModel, scene: &'a ImuScene, seed: Option<u64>) -> Result<Self, SimError> {
        scene.validate()?;
        let SceneTiming { dt, len } = validate_scene(&model.gyro.axes[0], &scene.scene, None)?;
        Ok(Self {
            sim: ImuSimulator::new(model, seed.unwrap_or(scene.scene.seed), dt)?,
            scene,
            rate: Rate::new(&scene.scene.rate),
            ambient: Ambient::new(&scene.scene.ambient),
            dt,
            k: 0,
            len,
            seg: 0,
        })
    }

    /// Number of samples of the run.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether the run has no samples (never, for a validated scene).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Sample period, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The turn-on draws of each channel (see [`ImuSimulator::turn_on`]).
    pub fn turn_on(&self) -> [(f64, f64); 6] {
        self.sim.turn_on()
    }
}

impl Iterator for ImuSceneSim<'_> {
    type Item = ImuSample;

    fn next(&mut self) -> Option<ImuSample> {
        if self.k >= self.len {
            return None;
        }
        let t = self.k as f64 * self.dt;
        self.k += 1;
        let segs = &self.scene.segments;
        while self.seg + 1 < segs.len() && segs[self.seg + 1].start_s <= t {
            self.seg += 1;
        }
        let inputs = self.scene.inputs(self.seg, t, self.rate.at(t));
        let temp_ambient_k = self.ambient.at(t);
        let output = self.sim.step(
            &inputs.rate_rad_s,
            &inputs.specific_force_m_s2,
            temp_ambient_k,
        );
        Some(ImuSample {
            t_s: t,
            segment: self.seg,
            inputs,
            temp_ambient_k,
            output,
        })
    }
}
